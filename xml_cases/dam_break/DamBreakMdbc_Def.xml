<?xml version="1.0" encoding="UTF-8"?>
<!-- The dam break of DamBreak_Def.xml with mDBC walls (DualSPHysics
     Boundary 2; SlipMode 1, vel=0, by default, ${slip} = 2 for no-slip):
     the wall particles take the density extrapolated from the fluid at
     their ghost nodes. The normals of the one wall group come from three
     <boundnormal_plane> operations, each selecting its particles with
     <onlypos> and placing its boundary half a dp past them
     (<point auto="true">): the floor (with the corners), the left wall and
     the right wall. Against Martin & Moyce as DamBreak_Def.xml; table in
     docs/VALIDATION.md. -->
<case name="DamBreakMdbc">
    <casedef>
        <vars>
            <var name="dp" value="0.0025" units_comment="m" comment="a / 40" />
            <var name="visco" value="0.01" comment="artificial viscosity alpha" />
            <var name="step" value="symplectic" comment="StepAlgorithm: symplectic, or verlet (VerletSteps 40)" />
            <var name="shifting" value="none" comment="particle shifting (Shifting): none, nobound, nofixed or full" />
            <var name="tfs" value="1.5" comment="ShiftTFS, the free-surface threshold of the shifting (0: none)" />
            <var name="slip" value="1" comment="SlipMode: 1 vel=0, 2 no-slip" />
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
                <pointmin x="-0.03" y="0" z="-0.03" />
                <pointmax x="0.63" y="0" z="0.35" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox>
                        <point x="-0.015" y="0" z="-0.015" />
                        <size x="0.63" y="0" z="0.335" />
                    </drawbox>
                    <setdrawmode mode="void" />
                    <drawbox comment="the tank's interior, open at the top">
                        <point x="0" y="0" z="0" />
                        <size x="0.6" y="0" z="0.33" />
                    </drawbox>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox comment="the water column a x 2a">
                        <point x="0" y="0" z="0" />
                        <size x="0.1" y="0" z="0.2" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <special>
            <initialize>
                <boundnormal_plane mkbound="0" comment="the floor and the corners">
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
            </initialize>
            <gauges interval="0.0025">
                <front name="front" z0="0" z1="0.02" />
                <swl name="column" x="0.0125" z0="0" z1="0.25" />
            </gauges>
        </special>
        <parameters>
            <parameter key="Boundary" value="2" comment="mDBC" />
            <parameter key="SlipMode" value="${slip}" />
            <parameter key="StepAlgorithm" value="${step}" />
            <parameter key="Kernel" value="wendland" />
            <parameter key="ViscoTreatment" value="artificial" />
            <parameter key="Visco" value="${visco}" />
            <parameter key="DensityDT" value="fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="Shifting" value="${shifting}" />
            <parameter key="ShiftCoef" value="-2" />
            <parameter key="ShiftTFS" value="${tfs}" />
            <parameter key="TimeMax" value="0.24" units_comment="s" comment="T = 3.36" />
            <parameter key="TimeOut" value="0.02" units_comment="s" />
        </parameters>
    </execution>
    <validation>
        <reference name="surge front" quantity="output" output="Gauges.csv" column="front [m]" statistic="history" file="reference.csv" x_column="T" y_column="Z" x_scale="0.0713944" y_scale="0.1" from="0.41" to="3" norm="max" tolerance="0.05" comment="x: T = t sqrt(2 g / a), sqrt(a / 2g) = 0.0713944 s; y: Z = x / a" source="Martin and Moyce 1952; issue: within 5 % for T &lt;= 3" />
    </validation>
</case>
