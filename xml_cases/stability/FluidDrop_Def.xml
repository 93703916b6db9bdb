<?xml version="1.0" encoding="UTF-8"?>
<!-- Stability suite, extreme fluid case (issue 6): a water column 0.1 m wide
     and 0.2 m high released from 10 times its height (its bottom 2 m above
     the floor of a tank 0.6 m wide) falls freely and hits the floor at about
     6.3 m/s, while the speed of sound (coefsound 20 on the column's height:
     28 m/s) is only 4.5 times that: the usual WCSPH rule c0 > 10 |v| is
     broken. The run must either reach TimeMax with the kinetic energy bounded
     by the potential energy released (m g (drop + column)) or stop with a
     diagnosis (dt collapse below DtMin, or more particles excluded than
     PartsOutMax), keeping the last good snapshot. -->
<case name="FluidDrop">
    <casedef>
        <vars>
            <var name="dp" value="0.01" units_comment="m" />
            <var name="drop" value="2.0" units_comment="m" comment="10 x the column height" />
            <var name="coefsound" value="20" />
            <var name="partsoutmax" value="0.2" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0.2" units_comment="m" comment="the column's height sets c0" />
            <gamma value="7" />
            <coefsound value="${coefsound}" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.65" y="0" z="2.3" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawbox comment="floor and side walls, 3 layers">
                        <point x="-0.03" y="0" z="-0.03" />
                        <size x="0.66" y="0" z="0.53" />
                    </drawbox>
                    <setdrawmode mode="void" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.6" y="0" z="0.5" />
                    </drawbox>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox comment="the column, 2 m up">
                        <point x="0.25" y="0" z="${drop}" />
                        <size x="0.1" y="0" z="0.2" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="symplectic" />
            <parameter key="Kernel" value="wendland" />
            <parameter key="ViscoTreatment" value="artificial" />
            <parameter key="Visco" value="0.05" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RhopOutMin" value="700" />
            <parameter key="RhopOutMax" value="1300" />
            <parameter key="PartsOutMax" value="${partsoutmax}" />
            <parameter key="TimeMax" value="1.0" units_comment="s" comment="impact at 0.64 s" />
            <parameter key="TimeOut" value="0.02" units_comment="s" />
        </parameters>
    </execution>
</case>
