<?xml version="1.0" encoding="UTF-8"?>
<!-- Case A (paper 3.1.1, Fig. 3-5): static mode-I SIF of an edge-cracked steel plate.
     Plate L = 8 mm (x) by W = 5 mm (z), edge crack a = 1 mm from the bottom edge at
     mid-length, traction sigma0 = 10 MPa on the left and right ends, plane strain.
     Reference: K_I = 0.7660 MPa sqrt(m) (Tada, paper Eq. 22); see reference.csv. -->
<case name="CaseA_RB">
    <casedef>
        <vars>
            <var name="dp" value="5e-5" units_comment="m" comment="lattice spacing (paper: 0.1 ... 0.02 mm)" />
            <var name="method" value="RB" comment="RB (remove bonds, Eq. 6) or RP (remove particles, Eq. 5)" />
        </vars>
        <geometry>
            <definition dp="${dp}" units_comment="m">
                <pointmin x="-1e-3" y="0" z="-1e-3" />
                <pointmax x="9e-3" y="0" z="6e-3" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="8e-3" y="0" z="5e-3" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="S50C" E="210e9" nu="0.3" rho="7800" model="plane_strain" thickness="1" comment="JIS S50C steel" units_comment="Pa, -, kg/m^3, -, m" />
        </materials>
        <solids>
            <solid mk="1" material="S50C" />
        </solids>
        <cracks>
            <crack name="edge" method="${method}" comment="edge crack a = 1 mm at x = L/2">
                <start x="4e-3" y="0" z="-1e-3" />
                <tip x="4e-3" y="0" z="1e-3" />
            </crack>
        </cracks>
        <boundaries>
            <traction name="left" mk="1" face="xmin" x="-10e6" z="0" units_comment="Pa" />
            <traction name="right" mk="1" face="xmax" x="10e6" z="0" units_comment="Pa" />
        </boundaries>
    </casedef>
    <execution>
        <special>
            <relaxation coefficient="adaptive" tolerance="1e-5" check_every="50" comment="dynamic relaxation to the static equilibrium" />
        </special>
        <parameters>
            <parameter key="TimeMax" value="1e-4" units_comment="s" comment="upper bound; relaxation stops the run when converged" />
            <parameter key="TimeOut" value="1e-5" units_comment="s" />
            <parameter key="DtSafety" value="0.8" comment="fraction of the stable LPM time step" />
        </parameters>
    </execution>
    <validation>
        <reference name="K_I" quantity="sif" crack="edge" value="0.7660e6" tolerance="0.02" units_comment="Pa m^0.5" source="Tada F(0.2) = 1.36666, paper Eq. 22; issue: within 2 % at Dp = 0.05 mm" />
        <reference name="K_I sigma_n" quantity="sif" crack="edge" estimator="sigma_n" value="0.7660e6" units_comment="Pa m^0.5" source="Tada F(0.2) = 1.36666, paper Eq. 22" />
    </validation>
</case>
