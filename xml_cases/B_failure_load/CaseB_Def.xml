<?xml version="1.0" encoding="UTF-8"?>
<!-- Case B (paper 3.1.2, Fig. 6): failure load of an edge-cracked plate.
     L = 2 m (x) by W = 0.25 m (z), edge crack a = 0.03 m from the bottom at
     mid-length, left and right edges pulled apart at 5 mm/s each, plane strain.
     E = 29.7 GPa, nu = 0.3, rho = 2700, sigma_UTS = 3.44 MPa, K_IC = 1 MPa sqrt(m).
     Reference: the far-field stress at the first fracture tends to
     sigma_crit = K_IC / (F(a/W) sqrt(pi a)) = 2.666 MPa (paper Eq. 23), then the
     crack runs unstably and the load drops (reference.csv). The far-field stress
     is the normal traction of BC 'right' in Reactions.csv. -->
<case name="CaseB">
    <casedef>
        <vars>
            <var name="dp" value="5e-3" units_comment="m" comment="paper: 5, 2.5, 1.25 mm" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="2.05" y="0" z="0.3" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="2" y="0" z="0.25" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="rock" E="29.7e9" nu="0.3" rho="2700" model="plane_strain" sigma_uts="3.44e6" K_IC="1e6" criterion="sif" units_comment="Pa, -, kg/m^3, -, Pa, Pa m^0.5" />
        </materials>
        <solids>
            <solid mk="1" material="rock" />
        </solids>
        <cracks>
            <crack name="edge" method="RB">
                <start x="1" y="0" z="-0.01" />
                <tip x="1" y="0" z="0.03" />
            </crack>
        </cracks>
        <boundaries>
            <velocity name="left" mk="1" face="xmin" x="-0.005" units_comment="m/s" />
            <velocity name="right" mk="1" face="xmax" x="0.005" units_comment="m/s" />
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="1e-4">
                <probe name="tip" x="1" y="0" z="0.03" />
            </probes>
        </special>
        <parameters>
            <parameter key="TimeMax" value="0.022" units_comment="s" comment="first fracture expected near 16.3 ms" />
            <parameter key="TimeOut" value="1e-3" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="sigma_crit" quantity="reaction_stress_at_first_fracture" boundary="right" value="2.666e6" tolerance="0.10" units_comment="Pa" source="K_IC / (F(0.12) sqrt(pi a)), paper Eq. 23; issue: within 10 % at Dp = 5 mm" />
    </validation>
</case>
