<?xml version="1.0" encoding="UTF-8"?>
<!-- Couette flow between mDBC no-slip plates: Couette_Def.xml with
     Boundary 2, SlipMode 2 (DualSPHysics' modified dynamic boundary
     conditions) on both plates, the sliding one a moving wall whose
     ghost nodes move with it. Each plate's boundary is the line half a dp
     beyond its first layer (z = 0 and z = L), its normal into the fluid
     (<boundnormal_plane> of <special><initialize>). The wall particles
     take the fluid's density extrapolated from their ghost nodes and its
     velocity there mirrored through the wall's own (0 and U), so that the
     viscous terms see no slip: the DBC plates' slip of 0.59 dp (the
     profile U (z + s) / (L + 2 s), -2.85 % slope at L/40) goes. Steady
     v(z) = U z / L; the transient of couette_reference.csv. Test
     couette_flow_between_mdbc_no_slip_plates_follows_the_series in
     tests/fluid.rs; docs/VALIDATION.md "mDBC walls". -->
<case name="CouetteMdbc">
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
            <initialize>
                <boundnormal_plane mkbound="0" comment="lower plate: the boundary half a dp above its top layer (z = 0)">
                    <point auto="true" />
                    <normal x="0" y="0" z="1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the sliding plate: the boundary at z = L, moving with it">
                    <point x="0" y="0" z="#L" />
                    <normal x="0" y="0" z="-1" />
                </boundnormal_plane>
            </initialize>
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
            <parameter key="Boundary" value="2" comment="mDBC" />
            <parameter key="SlipMode" value="2" comment="no-slip" />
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
        <reference name="steady centre velocity" quantity="output" output="Gauges.csv" column="v_0500 vx [m/s]" statistic="mean" over_from="0.75" over_to="0.8" value="5e-4" tolerance="0.01" source="U / 2 (couette_reference.csv, t = inf)" />
        <reference name="velocity at z = L/4" quantity="output" output="Gauges.csv" column="v_0250 vx [m/s]" statistic="mean" over_from="0.75" over_to="0.8" value="2.5e-4" tolerance="0.015" source="U z / L at z = L/4 (couette_reference.csv, t = inf)" />
    </validation>
</case>
