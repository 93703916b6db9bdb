<?xml version="1.0" encoding="UTF-8"?>
<!-- A submerged square box turned a quarter turn in still water, between
     mDBC walls (Boundary 2, SlipMode 1): a box 0.1 m x 0.1 m (a moving
     wall, <motion>) centred 0.2 m below the surface of water 0.4 m deep
     in a tank 0.6 m wide waits ${t0} s, turns 90 degrees about its centre
     at 180 degrees/s (0.5 s) and waits again. Each face's boundary lies
     half a dp past its outer particles (<boundnormal_plane> with <point
     auto>, the faces told apart by <onlypos>), and its ghost nodes turn
     with the box: after the quarter turn each face lies where its
     neighbour was and still takes the fluid's density from the fluid in
     front of it. The fluid's pressure force on the box (<force> gauge) is
     Archimedes' buoyancy rho0 g B^2 = 98.1 N/m up, before, during and
     after the turn (the turn is slow: 0.11 m/s at the corners, against
     c0 = 39.6 m/s; its dynamic pressure about 6 Pa against the 2 kPa of
     the hydrostatic one over the box). var bound = 1 gives the same box
     between DBC walls, slip = 2 no-slip walls (the GPU test's). Test turning_box_between_mdbc_walls_keeps_archimedes_buoyancy
     in tests/fluid.rs; docs/VALIDATION.md "mDBC walls". -->
<case name="TurningBoxMdbc">
    <casedef>
        <vars>
            <var name="dp" value="0.01" units_comment="m" />
            <var name="t0" value="0.3" units_comment="s: the wait before the turn" />
            <var name="tmax" value="1.2" units_comment="s" />
            <var name="tout" value="0.1" units_comment="s" />
            <var name="bound" value="2" comment="2: mDBC; 1: DBC (the normals left out with a warning)" />
            <var name="slip" value="1" comment="mDBC SlipMode: 1 (vel=0, the walls' own velocity), 2 (no-slip)" />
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
                <pointmax x="0.65" y="0" z="0.5" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox comment="the tank: walls three dp thick, open at the top">
                        <boxfill>solid</boxfill>
                        <point x="#-3*Dp" y="0" z="#-3*Dp" />
                        <size x="#0.6+6*Dp" y="0" z="#0.45+3*Dp" />
                    </drawbox>
                    <setdrawmode mode="void" />
                    <drawbox comment="the tank's interior">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.6" y="0" z="0.5" />
                    </drawbox>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox comment="the water, 0.4 m deep">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.6" y="0" z="0.4" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox comment="the box, its centre at (0.3, 0.2) m">
                        <boxfill>solid</boxfill>
                        <point x="0.25" y="0" z="0.15" />
                        <size x="0.1" y="0" z="0.1" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="1">
                <begin mov="1" start="0" />
                <wait id="1" duration="${t0}" next="2" />
                <mvrot id="2" duration="0.5" next="3">
                    <vel ang="180" units_comment="degrees/s" />
                    <axisp1 x="0.3" y="0" z="0.2" />
                    <axisp2 x="0.3" y="1" z="0.2" />
                </mvrot>
                <wait id="3" duration="100" />
            </objreal>
        </motion>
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
                    <onlypos><posmin x="0.6001" y="0" z="0" /><posmax x="1" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="-1" y="0" z="0" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's bottom: its lower half">
                    <onlypos><posmin x="0" y="0" z="0" /><posmax x="1" y="0" z="0.2" /></onlypos>
                    <point auto="true" />
                    <normal x="0" y="0" z="-1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's top: its upper half">
                    <onlypos><posmin x="0" y="0" z="0.2" /><posmax x="1" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="0" y="0" z="1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's left side (its corners with it)">
                    <onlypos><posmin x="0" y="0" z="0" /><posmax x="0.28" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="-1" y="0" z="0" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="1" comment="the box's right side (its corners with it)">
                    <onlypos><posmin x="0.32" y="0" z="0" /><posmax x="1" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="1" y="0" z="0" />
                </boundnormal_plane>
            </initialize>
            <gauges>
                <default>
                    <computedt value="0.01" units_comment="s" />
                </default>
                <force name="Box" mkbound="1" comment="the water's pressure force on the box (per metre of width)" />
                <pressure name="p_below" x="0.3" z="0.1" />
                <velocity name="v_right" x="0.37" z="0.2" comment="0.02 m off the box's right face (before the turn)" />
            </gauges>
        </special>
        <parameters>
            <parameter key="Boundary" value="${bound}" comment="2: mDBC" />
            <parameter key="SlipMode" value="${slip}" comment="1, vel=0: the walls' own velocity" />
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.05" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="${tout}" units_comment="s" />
        </parameters>
    </execution>
</case>
