<?xml version="1.0" encoding="UTF-8"?>
<!-- Solid-wall contact (paper Eq. 26-29, rigid-wall limit): a steel block
     (mk 1, 20 x 10 mm) falls obliquely (vx = 0.5, vz = -1 m/s, gravity) onto a
     floor of fixed wall particles (mkbound 10, three layers) across a gap of
     1 mm, hits it at about 1 ms and rests on it. The block shares no bond with
     the wall; only the pin-ball contact keeps it out. It must not pass into
     the wall, must not gain energy, and the contact (normal only, no
     friction) must stop the fall and keep the block on the floor. -->
<case name="Drop">
    <casedef>
        <vars>
            <var name="dp" value="1e-3" units_comment="m" />
            <var name="vx" value="0.5" units_comment="m/s" />
            <var name="vz" value="-1" units_comment="m/s" comment="the stability suite drops it at -100 m/s" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.004" />
                <pointmax x="0.04" y="0" z="0.02" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="10" />
                    <drawbox>
                        <point x="-0.01" y="0" z="-0.003" />
                        <size x="0.05" y="0" z="0.003" />
                    </drawbox>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0.001" />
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
        </solids>
        <collisions K="1200" comment="paper 3.4.1 value" />
        <initials>
            <velocity mk="1" x="${vx}" z="${vz}" units_comment="m/s" />
        </initials>
    </casedef>
    <execution>
        <parameters>
            <parameter key="TimeMax" value="4e-3" units_comment="s" comment="contact at about 1 ms" />
            <parameter key="TimeOut" value="4e-5" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
</case>
