<?xml version="1.0" encoding="UTF-8"?>
<!-- Case F (paper 3.4.2.2, Fig. 21-24; Rahimi et al.): a water column 100 mm
     wide and 140 mm high, held by two fixed walls, rests on a flexible plate
     4 mm thick spanning the 100 mm between the walls and clamped under them
     (5 mm at each end, both components fixed). Water: rho 1000, nu 1e-6 m^2/s
     (laminar + SPS), c0 = 60 m/s (the paper's, from Rahimi). Plate: E = 10 MPa,
     nu = 0.35, rho = 1200, plane stress. Released at rest with the hydrostatic
     density, the water loads the plate suddenly with 1373.4 Pa: the plate
     deflects, reaches its first peak (paper about 40 ms; a one-degree-of-
     freedom estimate with added mass and membrane stiffening 36 ms, 6.6 mm)
     and rebounds. The flawless plate has no failure criterion (the paper checks
     the coupling with it). Gauge: vertical deflection of the middle lower
     point (probe 'mid_low', Fig. 24). Paper resolutions Dp = 0.25 and
     0.125 mm; the test runs Dp = 1 mm with c0 = 20 m/s (var c0), which keeps
     c0 > 10 |v| here. The cracked plate: RahimiCrack_Def.xml. -->
<case name="RahimiPlate">
    <casedef>
        <vars>
            <var name="dp" value="0.25e-3" units_comment="m" comment="paper: 0.25e-3 and 0.125e-3" />
            <var name="step" value="2" comment="StepAlgorithm: 2 symplectic (fluid plus solid momentum to rounding), 1 Verlet (VerletSteps 40: one interaction a step, each fluid step at most one solid step, momentum conserved only between Euler steps; docs/VALIDATION.md, Verlet in coupled cases)" />
            <var name="c0" value="60" units_comment="m/s" comment="paper and Rahimi: 60" />
            <var name="tmax" value="0.08" units_comment="s" />
            <var name="E" value="10e6" units_comment="Pa" comment="the stability suite puts steel here (210e9, rho 7800)" />
            <var name="rho" value="1200" units_comment="kg/m^3" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsound value="${c0}" units_comment="m/s" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.03" />
                <pointmax x="0.11" y="0" z="0.17" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox comment="the plate, clamped under the walls (x &lt; 0 and x &gt; 0.1)">
                        <point x="-0.005" y="0" z="-0.004" />
                        <size x="0.11" y="0" z="0.004" />
                    </drawbox>
                    <setmkbound mk="10" />
                    <drawbox comment="left wall">
                        <point x="-0.005" y="0" z="0" />
                        <size x="0.005" y="0" z="0.16" />
                    </drawbox>
                    <drawbox comment="right wall">
                        <point x="0.1" y="0" z="0" />
                        <size x="0.005" y="0" z="0.16" />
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
            <material name="plate" E="${E}" nu="0.35" rho="${rho}" model="plane_stress" />
        </materials>
        <solids>
            <solid mk="1" material="plate" />
        </solids>
        <boundaries>
            <fixed name="clamp_left" mk="1" components="xz">
                <region><pointmin x="-0.006" z="-0.005" /><pointmax x="0" z="0.001" /></region>
            </fixed>
            <fixed name="clamp_right" mk="1" components="xz">
                <region><pointmin x="0.1" z="-0.005" /><pointmax x="0.106" z="0.001" /></region>
            </fixed>
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="2e-4">
                <probe name="mid_low" x="0.05" y="0" z="-0.004" />
            </probes>
            <gauges interval="2e-4">
                <pressure name="p_plate" x="0.05" y="0" z="0.003" />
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
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="1e-3" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="time of the first peak" quantity="output" output="Probe_mid_low.csv" column="uz [m]" statistic="time_of_min" over_to="0.05" value="0.040" tolerance="0.25" source="paper: rebound at about 40 ms; issue: first peak 30-50 ms" />
        <reference name="first peak deflection" quantity="output" output="Probe_mid_low.csv" column="uz [m]" statistic="min" over_to="0.05" value="-6.6e-3" tolerance="0.4" source="one-degree-of-freedom estimate with added mass and membrane stiffening (validation-cases.md)" />
    </validation>
</case>
