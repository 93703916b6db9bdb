<?xml version="1.0" encoding="UTF-8"?>
<!-- A floating box (DualSPHysics <floatings>) in still water: a box
     B = 0.2 m wide and H = 0.1 m high of density rhopbody = 500 kg/m^3 in
     a tank 0.8 m wide with water 0.3 m deep. Archimedes: it floats with
     the draft d = (rhopbody / rhop0) H = 0.05 m, its bottom at z = 0.25 m.
     It starts ${lift} m above that (the water drawn around and below it),
     heaves and settles; set turning (wy), it rocks about upright, as its
     metacentric height GM = B^2 / (12 d) - (H - d) / 2 = 0.042 m is
     positive. With
     rhob = 2000 it sinks and comes to rest on the floor; lifted above the
     water and thrown sideways (vx) it bounces off the right wall
     (RigidAlgorithm 1: the body meets the walls through the SPH pair
     terms, as the fluid does). Floating.csv holds its centre, velocity,
     angle and the fluid's (and the walls') force and torque. Tests
     floating_box_settles_at_the_archimedes_draft and
     box_thrown_against_a_wall_bounces_off_it in
     tests/fluid.rs; table in docs/VALIDATION.md. -->
<case name="FloatingBox">
    <casedef>
        <vars>
            <var name="dp" value="0.01" units_comment="m" />
            <var name="tmax" value="2" units_comment="s" />
            <var name="tout" value="0.1" units_comment="s" />
            <var name="lift" value="0.02" units_comment="m: the box's bottom starts at z = 0.25 m + lift" />
            <var name="rhob" value="500" units_comment="kg/m^3: the box's density" />
            <var name="vx" value="0" units_comment="m/s: the box's initial horizontal velocity" />
            <var name="vz" value="0" units_comment="m/s: the box's initial vertical velocity" />
            <var name="wy" value="0" units_comment="rad/s: the box's initial angular velocity about y" />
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
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.85" y="0" z="0.6" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox comment="the tank: walls three dp thick, open at the top">
                        <boxfill>solid</boxfill>
                        <point x="#-3*Dp" y="0" z="#-3*Dp" />
                        <size x="#0.8+6*Dp" y="0" z="#0.5+3*Dp" />
                    </drawbox>
                    <setdrawmode mode="void" />
                    <drawbox comment="the tank's interior">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.8" y="0" z="0.55" />
                    </drawbox>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox comment="the water, 0.3 m deep">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.8" y="0" z="0.3" />
                    </drawbox>
                    <setdrawmode mode="void" />
                    <drawbox comment="room for the box and the air gap below it when lifted">
                        <boxfill>solid</boxfill>
                        <point x="0.3" y="0" z="0.25" />
                        <size x="0.2" y="0" z="#0.1+${lift}" />
                    </drawbox>
                    <setdrawmode mode="full" />
                    <setmkbound mk="1" />
                    <drawbox comment="the box">
                        <boxfill>solid</boxfill>
                        <point x="0.3" y="0" z="#0.25+${lift}" />
                        <size x="0.2" y="0" z="0.1" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="1" rhopbody="${rhob}">
                <velini x="${vx}" y="0" z="${vz}" units_comment="m/s" />
                <omegaini x="0" y="${wy}" z="0" units_comment="rad/s" />
            </floating>
        </floatings>
    </casedef>
    <execution>
        <special>
            <gauges>
                <default>
                    <computedt value="0.01" units_comment="s" />
                </default>
                <swl name="water_left" x="0.1" z0="0.2" z1="0.4" />
            </gauges>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.05" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RigidAlgorithm" value="1" comment="SPH forces" />
            <parameter key="FtPause" value="0" units_comment="s" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="${tout}" units_comment="s" />
        </parameters>
    </execution>
</case>
