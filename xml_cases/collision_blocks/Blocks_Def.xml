<?xml version="1.0" encoding="UTF-8"?>
<!-- Pin-ball collision (paper Eq. 26-29): a steel block (mk 1) at 2 m/s hits a
     block at rest (mk 2) across a gap of 2 mm. The blocks share no bond; only
     the collision model keeps them apart. Momentum must be conserved, the
     blocks must not interpenetrate, and the collision must not create energy. -->
<case name="Blocks">
    <casedef>
        <vars>
            <var name="dp" value="1e-3" units_comment="m" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.01" />
                <pointmax x="0.06" y="0" z="0.02" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.02" y="0" z="0.01" />
                    </drawbox>
                    <setmksolid mk="2" />
                    <drawbox>
                        <point x="0.022" y="0" z="0" />
                        <size x="0.02" y="0" z="0.01" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="steel" E="210e9" nu="0.3" rho="7800" model="plane_strain" />
        </materials>
        <solids>
            <solid mk="1" material="steel" />
            <solid mk="2" material="steel" />
        </solids>
        <collisions K="1200" comment="paper 3.4.1 value" />
        <initials>
            <velocity mk="1" x="2" z="0" units_comment="m/s" />
        </initials>
    </casedef>
    <execution>
        <parameters>
            <parameter key="TimeMax" value="2e-3" units_comment="s" comment="contact at about 1 ms" />
            <parameter key="TimeOut" value="2e-5" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
</case>
