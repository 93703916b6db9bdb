<?xml version="1.0" encoding="UTF-8"?>
<!-- Case E (paper 3.4.2.1, Fig. 18-20, Table 1): single-edge notch bending.
     W = 0.04 m deep, span S = 4 W = 0.16 m (beam 0.18 m long, supports at
     x = 0.01 and 0.17 m on the bottom face), crack a = 0.01 m from the bottom
     at mid-span, P = 0.02 N on the top at mid-span, thickness B = 1 m.
     Reference: K_I = 0.52204 Pa sqrt(m) (paper Eq. 30); any linear elastic
     material gives the same K (the paper gives none): E = 1 GPa, nu = 0.3 here. -->
<case name="CaseE_SENB">
    <casedef>
        <vars>
            <var name="dp" value="5e-4" units_comment="m" comment="paper Table 1: 0.5, 0.25, 0.125, 0.0625 mm" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.005" y="0" z="-0.005" />
                <pointmax x="0.185" y="0" z="0.045" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.18" y="0" z="0.04" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="elastic" E="1e9" nu="0.3" rho="1000" model="plane_strain" thickness="1" />
        </materials>
        <solids>
            <solid mk="1" material="elastic" />
        </solids>
        <cracks>
            <crack name="notch" method="RB">
                <start x="0.09" y="0" z="-0.001" />
                <tip x="0.09" y="0" z="0.01" />
            </crack>
        </cracks>
        <boundaries>
            <force name="P" mk="1" z="-0.02" units_comment="N" comment="shared by the particle(s) nearest to the load point">
                <near x="0.09" y="0" z="0.04" />
            </force>
            <fixed name="support_left" mk="1" components="xz" comment="pin: also removes the rigid x translation, which would eat float32 digits of u">
                <near x="0.01" y="0" z="0" />
            </fixed>
            <fixed name="support_right" mk="1" components="z" comment="roller">
                <near x="0.17" y="0" z="0" />
            </fixed>
        </boundaries>
    </casedef>
    <execution>
        <special>
            <relaxation coefficient="adaptive" tolerance="1e-5" check_every="50" />
        </special>
        <parameters>
            <parameter key="TimeMax" value="0.05" units_comment="s" comment="upper bound; relaxation stops the run when converged" />
            <parameter key="TimeOut" value="0.005" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="K_I" quantity="sif" crack="notch" value="0.52204" tolerance="0.02" units_comment="Pa m^0.5" source="paper Eq. 30 (span 4 W); paper Table 1: -1.22 % at Dp = 0.5 mm" />
        <reference name="K_I sigma_n" quantity="sif" crack="notch" estimator="sigma_n" value="0.52204" units_comment="Pa m^0.5" source="paper Eq. 30" />
    </validation>
</case>
