<?xml version="1.0" encoding="UTF-8"?>
<!-- Momentum of a floating body and the fluid: a water block 0.3 m x
     0.2 m moving at (1, 0.5) m/s, with a floating box 0.1 m x 0.06 m at
     rest (rhopbody 800 kg/m^3) in its middle, no gravity and no walls, in
     a domain large enough for the 0.05 s of the run. The fluid's impulse
     on the box's particles is the pair terms' reaction, so the fluid's
     momentum (RunFluid.csv) plus the box's (its mass times the velocity in
     Floating.csv) stays constant to rounding while the water drags the box
     along. With tx = 0 and ry = 0 (DualSPHysics' <translationDOF x="0">
     and <rotationDOF y="0">) the box may only move along z: its x
     velocity and angle stay 0, the constraint takes up the water's push
     along x, and the z momentum of water plus box stays constant. Tests
     floating_body_and_fluid_conserve_momentum and
     a_body_held_along_x_moves_along_z_only in tests/fluid.rs. -->
<case name="FloatingMomentum">
    <casedef>
        <vars>
            <var name="dp" value="0.01" units_comment="m" />
            <var name="tx" value="1" comment="translationDOF x: 1 free, 0 fixed" />
            <var name="ry" value="1" comment="rotationDOF y: 1 free, 0 fixed" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="0" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <gamma value="7" />
            <speedsound value="20" units_comment="m/s" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.5" y="0" z="-0.5" />
                <pointmax x="1" y="0" z="0.8" />
            </definition>
            <commands>
                <mainlist>
                    <setmkfluid mk="0" />
                    <drawbox comment="the water">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.3" y="0" z="0.2" />
                    </drawbox>
                    <setdrawmode mode="void" />
                    <drawbox comment="room for the box">
                        <boxfill>solid</boxfill>
                        <point x="0.1" y="0" z="0.07" />
                        <size x="0.1" y="0" z="0.06" />
                    </drawbox>
                    <setdrawmode mode="full" />
                    <setmkbound mk="1" />
                    <drawbox comment="the box">
                        <boxfill>solid</boxfill>
                        <point x="0.1" y="0" z="0.07" />
                        <size x="0.1" y="0" z="0.06" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <initials>
            <velocity mkfluid="0" x="1" y="0" z="0.5" />
        </initials>
        <floatings>
            <floating mkbound="1">
                <rhopbody value="800" />
                <translationDOF x="${tx}" y="1" z="1" comment="0: no motion along that axis" />
                <rotationDOF x="1" y="${ry}" z="1" comment="0: no turn about that axis" />
            </floating>
        </floatings>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="TimeMax" value="0.05" units_comment="s" />
            <parameter key="TimeOut" value="0.005" units_comment="s" />
        </parameters>
    </execution>
</case>
