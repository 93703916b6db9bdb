<?xml version="1.0" encoding="UTF-8"?>
<!-- The hydrostatic tank of TankDS_Def.xml with mDBC walls (DualSPHysics
     Boundary 2, SlipMode 1: the wall particles take the density
     extrapolated from the fluid at their ghost nodes): the normals of the
     one wall group by three <boundnormal_plane> operations of
     <special><initialize>, each selecting its particles with <onlypos> and
     placing its boundary half a dp past them (<point auto="true">): the
     floor at z = -0.005 m (the corners with it), the side walls at
     x = -0.005 m and x = 0.505 m. Test hydrostatic_tank_with_mdbc_walls_settles_to_rho_g_h
     in tests/fluid.rs; table in docs/VALIDATION.md. -->
<case name="TankMdbc">
    <casedef>
        <vars>
            <var name="dp" value="0.01" units_comment="m" />
            <var name="tmax" value="1" units_comment="s" comment="the GPU test runs 0.1 s" />
            <var name="tout" value="0.1" units_comment="s" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <hdp value="1.5" comment="h = 1.5 dp, as in the paper" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.55" y="0" z="0.5" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>actual | bound</setshapemode>
                    <setmkbound mk="0" />
                    <drawbox comment="wall layer 1">
                        <boxfill>bottom | left | right</boxfill>
                        <point x="-0.01" y="0" z="-0.01" />
                        <size x="0.52" y="0" z="0.44" />
                    </drawbox>
                    <drawbox comment="wall layer 2">
                        <boxfill>bottom | left | right</boxfill>
                        <point x="-0.02" y="0" z="-0.02" />
                        <size x="0.54" y="0" z="0.45" />
                    </drawbox>
                    <drawbox comment="wall layer 3">
                        <boxfill>bottom | left | right</boxfill>
                        <point x="-0.03" y="0" z="-0.03" />
                        <size x="0.56" y="0" z="0.46" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <fillbox x="0.25" y="0" z="0.1">
                        <modefill>void</modefill>
                        <point x="0" y="0" z="0" />
                        <size x="0.5" y="0" z="0.3" />
                    </fillbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <special>
            <initialize>
                <boundnormal_plane mkbound="0" comment="the floor and the corners">
                    <onlypos><posmax x="1" y="0" z="-0.005" /></onlypos>
                    <point auto="true" />
                    <normal x="0" y="0" z="1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="0" comment="the left wall">
                    <onlypos><posmin x="-1" y="0" z="-0.004" /><posmax x="-0.005" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="1" y="0" z="0" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="0" comment="the right wall">
                    <onlypos><posmin x="0.505" y="0" z="-0.004" /><posmax x="1" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="-1" y="0" z="0" />
                </boundnormal_plane>
            </initialize>
            <gauges>
                <default>
                    <computedt value="0.01" comment="Time between measurements" units_comment="s" />
                    <output value="true" comment="Gauges.csv is always written" />
                    <_computetime start="0" end="1" comment="switched off by its underscore, as in DualSPHysics" />
                </default>
                <pressure name="p_bottom" x="0.25" y="0" z="0.03" />
                <swl name="surface" x="0.25" z0="0.2" z1="0.4" />
                <swl name="surface_ds" comment="the DualSPHysics form, from below the floor up">
                    <pointdp coefdp="0.5" comment="Distance between check points (value=coefdp*Dp)" />
                    <point0 x="0.25" y="0" z="-0.05" />
                    <point2 x="0.25" y="0" z="0.45" />
                </swl>
                <swl name="edge" comment="along z = 0.15 m towards the right wall: the water's edge">
                    <point0 x="0.25" y="0" z="0.15" />
                    <point2 x="0.55" y="0" z="0.15" />
                </swl>
                <force name="walls" mkbound="0" comment="the fluid's pressure force on the tank: its weight, downwards" />
                <maxz name="top">
                    <point0 x="0.25" y="0" z="0" />
                    <height value="0.45" />
                    <distlimit coefdp="1" />
                </maxz>
            </gauges>
        </special>
        <parameters>
            <parameter key="Boundary" value="2" comment="mDBC" />
            <parameter key="SlipMode" value="1" comment="vel=0" />
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="1: cubic, 2: wendland" />
            <parameter key="ViscoTreatment" value="1" comment="1: artificial, 2: laminar+sps" />
            <parameter key="Visco" value="0.05" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="0: none, 1: Molteni, 2: Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RhopOutMin" value="700" />
            <parameter key="RhopOutMax" value="1300" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="${tout}" units_comment="s" />
        </parameters>
    </execution>
    <validation>
        <reference name="bottom pressure" quantity="output" output="Gauges.csv" column="p_bottom [Pa]" statistic="mean" over_from="0.5" over_to="1" value="2648.7" tolerance="0.01" source="rho0 g (h - z) at z = 0.03 m; issue: within 1 % once settled" />
        <reference name="free-surface drift" quantity="output" output="Gauges.csv" column="surface [m]" statistic="drift" value="0" tolerance="0.0333" source="no drift beyond 1 dp (0.01 m, 3.3 % of the 0.3 m depth) over 1 s" />
    </validation>
</case>
