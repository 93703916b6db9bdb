<?xml version="1.0" encoding="UTF-8"?>
<!-- Couette flow: the upper plate slides at U along a channel periodic in
     x (the moving boundary leaves the period at one end and comes back at
     the other), the lower plate fixed, the fluid at rest at t = 0; the
     Poiseuille channel of Poiseuille_Def.xml beside it without the body
     force. Plates L = 1 mm apart (the wall particles' surfaces), nu = 1e-6
     m^2/s, U = 1 mm/s (Re = U L / nu = 1). Steady profile v(z) = U z / L;
     the transient v(z, t) = U z / L + sum_n 2 U (-1)^n / (n pi)
     sin(n pi z / L) exp(-n^2 pi^2 nu t / L^2) (couette_reference.csv; the
     slowest mode's e-folding time 0.101 s). The plate moves 0.8 mm, 1.6
     periods, by 0.8 s. dp = L/40 (the test's), c0 = 0.1 m/s (Mach 0.01).
     Test couette_flow_under_a_plate_sliding_across_the_period_follows_the_series
     in tests/fluid.rs; docs/VALIDATION.md "Periodic boundaries". -->
<case name="Couette">
    <casedef>
        <vars>
            <var name="tmax" value="0.8" units_comment="s: the slowest mode then at 4e-4 of its start" />
            <var name="tout" value="0.05" units_comment="s" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="0" units_comment="m/s^2: none (the plate drives the flow)" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <gamma value="7" />
            <speedsound value="0.1" units_comment="m/s" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <predefinition>
                <newvar L="0.001" _rem="m: the plates' gap" />
                <newvar period="0.0005" _rem="m: the period along x" />
                <newvar U="0.001" _rem="m/s: the upper plate's speed" />
                <newvar dp0="L/40" _rem="m: the particle spacing (gencase --var dp0=... for others)" />
            </predefinition>
            <definition dp="#dp0" units_comment="m">
                <pointmin x="0" y="0" z="#-3*dp0" />
                <pointmax x="#period" y="0" z="#L+3*dp0" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox comment="lower plate: three layers below z = 0">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="#-3*dp0" />
                        <size x="#period" y="0" z="#3*dp0" />
                    </drawbox>
                    <setmkbound mk="1" comment="the sliding plate" />
                    <drawbox comment="upper plate: three layers above z = L">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="#L" />
                        <size x="#period" y="0" z="#3*dp0" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox comment="the fluid between the plates">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="#period" y="0" z="#L" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="1">
                <begin mov="1" start="0" />
                <mvrect id="1" duration="1000">
                    <vel x="#U" y="0" z="0" units_comment="m/s" />
                </mvrect>
            </objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <gauges>
                <default>
                    <computedt value="0.01" units_comment="s" />
                </default>
                <velocity name="v_0125"><point x="#period/2" y="0" z="#0.125*L" /></velocity>
                <velocity name="v_0250"><point x="#period/2" y="0" z="#0.25*L" /></velocity>
                <velocity name="v_0375"><point x="#period/2" y="0" z="#0.375*L" /></velocity>
                <velocity name="v_0500"><point x="#period/2" y="0" z="#0.5*L" /></velocity>
                <velocity name="v_0625"><point x="#period/2" y="0" z="#0.625*L" /></velocity>
                <velocity name="v_0750"><point x="#period/2" y="0" z="#0.75*L" /></velocity>
                <velocity name="v_0875"><point x="#period/2" y="0" z="#0.875*L" /></velocity>
                <velocity name="v_edge" comment="on the period's end: the images across it"><point x="0" y="0" z="#0.5*L" /></velocity>
            </gauges>
        </special>
        <parameters>
            <parameter key="XPeriodicIncY" value="0" comment="periodic along x" />
            <parameter key="XPeriodicIncZ" value="0" comment="periodic along x, no shift in z" />
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="3" comment="laminar, without SPS (DualSPHysics 5.4; 2, laminar + SPS, gives the same velocities to 7 digits here, 15 % slower)" />
            <parameter key="Visco" value="1e-6" units_comment="m^2/s: the kinematic viscosity nu" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="${tout}" units_comment="s" />
        </parameters>
    </execution>
    <validation>
        <reference name="steady centre velocity" quantity="output" output="Gauges.csv" column="v_0500 vx [m/s]" statistic="mean" over_from="0.75" over_to="0.8" value="5e-4" tolerance="0.01" source="U / 2 (couette_reference.csv, t = inf): the DBC slip at both plates cancels at mid-gap" />
        <reference name="velocity at z = L/4" quantity="output" output="Gauges.csv" column="v_0250 vx [m/s]" statistic="mean" over_from="0.75" over_to="0.8" value="2.5e-4" tolerance="0.05" source="U z / L at z = L/4 (couette_reference.csv, t = inf)" />
    </validation>
</case>
