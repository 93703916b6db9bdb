<?xml version="1.0" encoding="UTF-8"?>
<!-- Case G (paper 3.4.1, Fig. 14-17): the elastic gate with fracture. The
     water column of the Antoci gate (100 mm wide, 140 mm high, x in [0, 0.1] m,
     against the left wall) stands against a rubber gate 5 mm thick
     (x in [0.1, 0.105] m) that is clamped at the bottom: the gate goes on
     below the floor into a slot of the floor (z < 0) whose particles are
     fixed, and its free length above the floor is 79 mm. Nothing holds the
     water above the gate's free top: released, the column collapses over and
     against the gate (a dam break). Gate (paper): E = 12 MPa, nu = 0.33,
     rho = 1100, plane strain, sigma_UTS = 0.52 MPa with the Rankine criterion
     only (no K_IC, as in Wu et al. 2016); pin-ball collision with K = 1200
     between non-bonded solid particles and between the gate and the floor.
     Assumptions (Fig. 14 and Wu et al.'s geometry are not available here; see
     GEOMETRY.md): the gate's wet face is the column's free face, as in
     Antoci's set-up; the clamp is the floor itself (the slot); the floor runs
     on to x = 0.5 m and is open there. Water: coefsound 20, laminar + SPS,
     nu = 1e-6 m^2/s. Paper: the gate bends, is detached from its support by
     about 0.12 s, touches the floor at about 0.16 s, slides and stops by about
     0.26 s (Fig. 17, x-displacement of point A, the middle of the gate's tip,
     reaches a plateau). The <validation> takes the first failure (the root
     breaks; the paper's tip speeds up at about 0.1 s) and three times from the
     run: the first snapshot in which point A has no path of intact bonds to
     the clamp (detached), the tip down at the floor for good (settling time of
     uz of probe A) and the tip at rest (settling time of its ux). -->
<case name="GateBreak">
    <casedef>
        <vars>
            <var name="dp" value="1.25e-3" units_comment="m" comment="the test runs 1.25e-3 for 0.25 s" />
            <var name="step" value="2" comment="StepAlgorithm: 2 symplectic (fluid plus solid momentum to rounding), 1 Verlet (VerletSteps 40: one interaction a step, each fluid step at most one solid step, momentum conserved only between Euler steps; docs/VALIDATION.md, Verlet in coupled cases)" />
            <var name="tmax" value="0.4" units_comment="s" />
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
                <pointmax x="0.5" y="0" z="0.18" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="10" />
                    <drawbox comment="floor, 7.5 mm (3 layers at dp = 2.5 mm)">
                        <point x="-0.0075" y="0" z="-0.0075" />
                        <size x="0.5075" y="0" z="0.0075" />
                    </drawbox>
                    <drawbox comment="left wall">
                        <point x="-0.0075" y="0" z="0" />
                        <size x="0.0075" y="0" z="0.16" />
                    </drawbox>
                    <setmksolid mk="1" />
                    <drawbox comment="the gate, through the floor's slot (z &lt; 0, clamped) up to its free top at z = 0.079">
                        <point x="0.1" y="0" z="-0.0075" />
                        <size x="0.005" y="0" z="0.0865" />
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
            <material name="rubber" E="12e6" nu="0.33" rho="1100" model="plane_strain" sigma_uts="0.52e6" criterion="rankine" units_comment="Pa, -, kg/m^3, -, Pa" />
        </materials>
        <solids>
            <solid mk="1" material="rubber" />
        </solids>
        <collisions K="1200" comment="paper 3.4.1 value" />
        <boundaries>
            <fixed name="clamp" mk="1" components="xz">
                <region><pointmin x="0.099" z="-0.008" /><pointmax x="0.106" z="0" /></region>
            </fixed>
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="2e-3">
                <probe name="A" x="0.1025" y="0" z="0.079" />
                <probe name="root" x="0.1" y="0" z="0.0004" comment="the wet face just above the floor (the free row, not the clamped one below): the largest bending tension" />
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
            <parameter key="TimeOut" value="5e-3" units_comment="s" comment="the resolution of the detachment time" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="root breaks" quantity="first_fracture_time" value="0.10" tolerance="0.25" source="paper 3.4.1, Fig. 17: the tip's speed increases suddenly at about 0.1 s, immediately after the gate is detached" />
        <reference name="detached" quantity="separation_time" boundary="clamp" x="0.1025" z="0.079" value="0.12" tolerance="0.25" source="paper 3.4.1: the entire gate detached from the bottom support at about 0.12 s" />
        <reference name="floor contact" quantity="output" output="Probe_A.csv" column="uz [m]" statistic="settle_time" fraction="0.05" value="0.16" tolerance="0.25" source="paper 3.4.1, Fig. 15(d): the gate touches the floor at about 0.16 s" />
        <reference name="stop" quantity="output" output="Probe_A.csv" column="ux [m]" statistic="settle_time" fraction="0.05" value="0.26" tolerance="0.25" source="paper 3.4.1, Fig. 17: the tip's x-displacement forms a plateau after about 0.26 s" />
    </validation>
</case>
