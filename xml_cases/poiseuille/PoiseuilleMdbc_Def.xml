<?xml version="1.0" encoding="UTF-8"?>
<!-- The Poiseuille channel of Poiseuille_Def.xml between mDBC no-slip
     plates (DualSPHysics Boundary 2, SlipMode 2): the plates are two wall
     groups (mk 0 below, mk 1 above), each given its boundary by a
     <boundnormal_plane> of <special><initialize>: the lower one half a dp
     above its top layer (<point auto="true">, z = 0), the upper one at
     z = L. The wall particles take the density of the fluid extrapolated
     to them from their ghost nodes and the fluid's velocity there mirrored
     through the wall's (zero), so that the viscous terms see no slip: the
     flow meets Morris' solution (reference.csv) where the DBC plates of
     Poiseuille_Def.xml let it run 13 % (L/20) and 7.3 % (L/40) ahead.
     Test poiseuille_flow_between_mdbc_no_slip_plates_meets_morris in
     tests/fluid.rs; table in docs/VALIDATION.md. -->
<case name="PoiseuilleMdbc">
    <casedef>
        <vars>
            <var name="tmax" value="0.8" units_comment="s: the slowest mode then at 4e-4 of its start" />
            <var name="tout" value="0.05" units_comment="s" />
        </vars>
        <constantsdef>
            <gravity x="1e-4" y="0" z="0" units_comment="m/s^2: the body force F along x" />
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
                    <setmkbound mk="1" />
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
    </casedef>
    <execution>
        <special>
            <initialize>
                <boundnormal_plane mkbound="0" comment="lower plate: the boundary half a dp above its top layer (z = 0)">
                    <point auto="true" />
                    <normal x="0" y="0" z="1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="upper plate: the boundary at z = L">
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
            <parameter key="Boundary" value="2" comment="mDBC" />
            <parameter key="SlipMode" value="2" comment="no-slip" />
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
        <reference name="steady centre velocity" quantity="output" output="Gauges.csv" column="v_0500 vx [m/s]" statistic="mean" over_from="0.75" over_to="0.8" value="1.25e-5" tolerance="0.01" source="F L^2 / (8 nu) (reference.csv, t = inf); mDBC no-slip walls: -1.75 % at L/20, -0.18 % at L/40" />
        <reference name="velocity at z = L/4" quantity="output" output="Gauges.csv" column="v_0250 vx [m/s]" statistic="mean" over_from="0.75" over_to="0.8" value="9.375e-6" tolerance="0.02" source="F z (L - z) / (2 nu) at z = L/4 (reference.csv, t = inf)" />
    </validation>
</case>
