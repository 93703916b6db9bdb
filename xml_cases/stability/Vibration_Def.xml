<?xml version="1.0" encoding="UTF-8"?>
<!-- Stability suite: undamped free vibration. A free steel plate 100 x 20 mm
     (Dp = 1 mm, 2,000 particles) is stretched by a smooth traction pulse on
     both ends (triangle, 0 -> 1 MPa -> 0 over 40 us), then vibrates freely:
     nothing does work after 40 us, so kinetic + strain energy must stay
     constant. TimeMax = 14.354 ms is 100,000 steps at 0.8 dt_crit. The
     variables also serve the time-step tests: nu (stiff nu -> 0.5, auxetic
     nu < 0), a forced step dt (default auto) and DtSafety. -->
<case name="Vibration">
    <casedef>
        <vars>
            <var name="dp" value="1e-3" units_comment="m" />
            <var name="nu" value="0.3" />
            <var name="dt" value="auto" units_comment="s" comment="auto: DtSafety x dt_crit" />
            <var name="safety" value="0.8" />
            <var name="tmax" value="1.4354e-2" units_comment="s" comment="1e5 steps at 0.8 dt_crit" />
            <var name="tout" value="1e-4" units_comment="s" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.01" />
                <pointmax x="0.11" y="0" z="0.03" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.1" y="0" z="0.02" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="steel" E="210e9" nu="${nu}" rho="7800" model="plane_strain" />
        </materials>
        <solids>
            <solid mk="1" material="steel" />
        </solids>
        <boundaries>
            <traction name="left" mk="1" face="xmin" x="-1e6" units_comment="Pa">
                <profile type="table">
                    <point t="0" v="0" />
                    <point t="2e-5" v="1" />
                    <point t="4e-5" v="0" />
                </profile>
            </traction>
            <traction name="right" mk="1" face="xmax" x="1e6" units_comment="Pa">
                <profile type="table">
                    <point t="0" v="0" />
                    <point t="2e-5" v="1" />
                    <point t="4e-5" v="0" />
                </profile>
            </traction>
        </boundaries>
    </casedef>
    <execution>
        <parameters>
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="${tout}" units_comment="s" />
            <parameter key="DtSafety" value="${safety}" />
            <parameter key="Dt" value="${dt}" units_comment="s" />
        </parameters>
    </execution>
</case>
