<?xml version="1.0" encoding="UTF-8"?>
<!-- Elastic gate (Antoci, Gallati & Sibilla 2007; paper 3.4.1 builds case G on
     it): a water column 100 mm wide and 140 mm high (x in [0, 0.1] m) is held
     by a rubber gate 5 mm thick (x in [0.1, 0.105] m) whose free length is
     79 mm: the gate's particles above z = 79 mm are clamped (both components
     fixed), and a fixed wall continues above them to hold the water. The free
     lower end sits on the floor level (no gap, as in SPHinXsys and fsi_etvf);
     released, the water pushes the gate open and escapes under it onto the
     floor downstream (open at x = 0.3 m). Rubber: rho 1100, E = 12 MPa,
     nu = 0.4, plane strain (the values most replications use; see
     GEOMETRY.md). Water: c0 = 20 sqrt(g h) (coefsound 20), laminar + SPS
     with nu = 1e-6 m^2/s. Gauge: the free end's downstream corner (probe
     'tip', Antoci's measured point), against antoci_experiment.csv. -->
<case name="ElasticGate">
    <casedef>
        <vars>
            <var name="dp" value="1e-3" units_comment="m" comment="the test runs 2.5e-3" />
            <var name="step" value="2" comment="StepAlgorithm: 2 symplectic (fluid plus solid momentum to rounding), 1 Verlet (VerletSteps 40: one interaction a step, each fluid step at most one solid step, momentum conserved only between Euler steps; docs/VALIDATION.md, Verlet in coupled cases)" />
            <var name="tmax" value="0.4" units_comment="s" />
            <var name="E" value="12e6" units_comment="Pa" comment="the replications use 7.8-12 MPa (GEOMETRY.md)" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.02" y="0" z="-0.02" />
                <pointmax x="0.3" y="0" z="0.18" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="10" />
                    <drawbox comment="floor, 3 layers at dp = 2.5 mm (7.5 mm)">
                        <point x="-0.0075" y="0" z="-0.0075" />
                        <size x="0.3075" y="0" z="0.0075" />
                    </drawbox>
                    <drawbox comment="left wall">
                        <point x="-0.0075" y="0" z="0" />
                        <size x="0.0075" y="0" z="0.16" />
                    </drawbox>
                    <drawbox comment="wall above the gate's clamp">
                        <point x="0.1" y="0" z="0.09" />
                        <size x="0.005" y="0" z="0.07" />
                    </drawbox>
                    <setmksolid mk="1" />
                    <drawbox comment="the gate: free below z = 0.079, clamped above">
                        <point x="0.1" y="0" z="0" />
                        <size x="0.005" y="0" z="0.09" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.1" y="0" z="0.14" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="rubber" E="${E}" nu="0.4" rho="1100" model="plane_strain" />
        </materials>
        <solids>
            <solid mk="1" material="rubber" />
        </solids>
        <boundaries>
            <fixed name="clamp" mk="1" components="xz">
                <region><pointmin x="0.099" z="0.079" /><pointmax x="0.106" z="0.091" /></region>
            </fixed>
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="2e-3">
                <probe name="tip" x="0.105" y="0" z="0" />
            </probes>
            <gauges interval="2e-3">
                <front name="front" z0="0" z1="0.02" />
            </gauges>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="${step}" comment="2 symplectic, 1 Verlet" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="2" comment="laminar+sps" />
            <parameter key="Visco" value="1e-6" units_comment="m^2/s" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RhopOutMin" value="700" />
            <parameter key="RhopOutMax" value="1300" />
            <parameter key="PartsOutMax" value="1" comment="the water runs out of the open end" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="0.01" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="tip opening dx" quantity="output" output="Probe_tip.csv" column="ux [m]" statistic="history" file="antoci_experiment.csv" x_column="t [s]" y_column="dx [m]" norm="l2" tolerance="0.15" source="Antoci et al. 2007, measured (two public digitisations, antoci_experiment.csv)" />
        <reference name="tip rise dy" quantity="output" output="Probe_tip.csv" column="uz [m]" statistic="history" file="antoci_experiment.csv" x_column="t [s]" y_column="dy [m]" from="0.0399" norm="l2" tolerance="0.2" source="Antoci et al. 2007, measured" />
    </validation>
</case>
