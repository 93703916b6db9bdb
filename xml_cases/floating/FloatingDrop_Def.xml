<?xml version="1.0" encoding="UTF-8"?>
<!-- A floating box on a dry floor (DualSPHysics' RigidAlgorithm 1: the
     body meets the wall particles through the SPH pair terms, as the fluid
     does): a box 0.2 m x 0.1 m of rhopbody 800 kg/m^3 (16 kg/m, weight
     156.96 N/m) above a floor three particles thick, no water near it
     (the puddle at the far end only makes it a fluid case). With drop = 0
     it is set on the floor (its particles a dp above the floor's) and
     rests there: the pressures of the pairs carry its weight. Dropped
     from drop = 0.05 m it strikes at 1 m/s and bounces, the artificial
     viscosity taking a few per cent of its energy at each blow. The
     pusher, a <motion> wall standing 7 dp left of the box, moves at push
     m/s (0: it stands still); set on the floor (drop = 0), the box is
     pushed along by it through the same pair terms. Tests
     box_set_on_a_dry_floor_rests_on_it,
     box_dropped_on_a_dry_floor_bounces_off_it and
     a_moving_wall_pushes_a_box_along_the_floor in tests/fluid.rs; table in
     docs/VALIDATION.md. -->
<case name="FloatingDrop">
    <casedef>
        <vars>
            <var name="dp" value="0.01" units_comment="m" />
            <var name="tmax" value="1" units_comment="s" />
            <var name="drop" value="0.05" units_comment="m: the box's bottom starts this far above the floor's particles" />
            <var name="rhob" value="800" units_comment="kg/m^3: the box's density" />
            <var name="push" value="0" units_comment="m/s: the speed of the pusher (a moving wall left of the box)" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <gamma value="7" />
            <speedsound value="20" units_comment="m/s" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.65" y="0" z="0.4" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox comment="the floor, three dp thick">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="#-3*Dp" />
                        <size x="0.6" y="0" z="#3*Dp" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox comment="a puddle at the far end, clear of the box">
                        <boxfill>solid</boxfill>
                        <point x="0.5" y="0" z="0" />
                        <size x="0.1" y="0" z="0.03" />
                    </drawbox>
                    <setmkbound mk="2" />
                    <drawbox comment="the pusher, a wall 3 dp thick on the floor left of the box (a motion group)">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="#3*Dp" y="0" z="0.08" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox comment="the box">
                        <boxfill>solid</boxfill>
                        <point x="0.1" y="0" z="${drop}" />
                        <size x="0.2" y="0" z="0.1" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="2">
                <begin mov="1" start="0" />
                <mvrect id="1" duration="1000">
                    <vel x="${push}" y="0" z="0" units_comment="m/s" />
                </mvrect>
            </objreal>
        </motion>
        <floatings>
            <floating mkbound="1" rhopbody="${rhob}" />
        </floatings>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.05" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="RigidAlgorithm" value="1" comment="SPH solid-solid interaction" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="0.01" units_comment="s" />
        </parameters>
    </execution>
</case>
