<?xml version="1.0" encoding="UTF-8"?>
<!-- The floating box of FloatingBox_Def.xml with mDBC walls (Boundary 2,
     SlipMode 1: DualSPHysics' modified dynamic boundary conditions): the
     tank's floor and sides and the box's four faces each get their
     boundary half a dp past their outer particles (<boundnormal_plane>
     with <point auto>, the faces told apart by <onlypos>), and the box's
     ghost nodes move and turn with it. The wall particles take the
     fluid's density extrapolated from their ghost nodes, so the pressure
     acts on the box's faces rather than a DBC gap (about 1.3 dp) beyond
     them: the box floats at Archimedes' draft d = (rhopbody / rhop0) H =
     0.05 m, its centre at z = 0.30 m, where the DBC box floats 1.31 dp
     high at dp = 0.01 m. Test floating_box_with_mdbc_walls_floats_at_the_archimedes_draft
     in tests/fluid.rs; docs/VALIDATION.md "Floating bodies". -->
<case name="FloatingBoxMdbc">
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
            <initialize>
                <boundnormal_plane mkbound="0" comment="the tank's floor and its corners">
                    <onlypos><posmax x="1" y="0" z="-0.0001" /></onlypos>
                    <point auto="true" />
                    <normal x="0" y="0" z="1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="0" comment="the left wall">
                    <onlypos><posmin x="-1" y="0" z="0" /><posmax x="-0.0001" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="1" y="0" z="0" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="0" comment="the right wall">
                    <onlypos><posmin x="0.8001" y="0" z="0" /><posmax x="1" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="-1" y="0" z="0" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's bottom: its lower half">
                    <onlypos><posmin x="0" y="0" z="0" /><posmax x="1" y="0" z="#0.3+${lift}" /></onlypos>
                    <point auto="true" />
                    <normal x="0" y="0" z="-1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's top: its upper half">
                    <onlypos><posmin x="0" y="0" z="#0.3+${lift}" /><posmax x="1" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="0" y="0" z="1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's left side (its corners with it)">
                    <onlypos><posmin x="0" y="0" z="0" /><posmax x="0.33" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="-1" y="0" z="0" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's right side (its corners with it)">
                    <onlypos><posmin x="0.47" y="0" z="0" /><posmax x="1" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="1" y="0" z="0" />
                </boundnormal_plane>
            </initialize>
            <gauges>
                <default>
                    <computedt value="0.01" units_comment="s" />
                </default>
                <swl name="water_left" x="0.1" z0="0.2" z1="0.4" />
            </gauges>
        </special>
        <parameters>
            <parameter key="Boundary" value="2" comment="mDBC" />
            <parameter key="SlipMode" value="1" comment="vel=0: the walls' own velocity (DualSPHysics 5.0's mDBC)" />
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
