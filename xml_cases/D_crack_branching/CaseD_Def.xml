<?xml version="1.0" encoding="UTF-8"?>
<!-- Case D (paper 3.3, Fig. 10-13): dynamic crack branching. In the paper's
     Fig. 3 layout: plate W = 0.1 m high (z) and L = 0.04 m long (x), edge crack
     a = 0.05 m from the bottom edge at mid-length, step traction sigma0 = 1 MPa
     on the left and right edges. E = 32 GPa, nu = 0.2, rho = 2450,
     sigma_UTS = 12 MPa, K_IC = 0.316 MPa sqrt(m) (G_f = 3 J/m^2), plane strain:
     c1 = 3809.5, c2 = 2332.8, c_R = 2125.2 m/s.
     Paper: initiation at ~11 us, tip speed ~1500 m/s, branching at ~33 us
     (FEM: 30.2 us); see reference.csv. -->
<case name="CaseD">
    <casedef>
        <vars>
            <var name="dp" value="2.5e-4" units_comment="m" comment="paper: 0.25, 0.125, 0.0625 mm" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.002" y="0" z="-0.002" />
                <pointmax x="0.042" y="0" z="0.102" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.04" y="0" z="0.1" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="glass" E="32e9" nu="0.2" rho="2450" model="plane_strain" sigma_uts="12e6" K_IC="0.316e6" criterion="sif" />
        </materials>
        <solids>
            <solid mk="1" material="glass" />
        </solids>
        <cracks>
            <crack name="notch" method="RB">
                <start x="0.02" y="0" z="-0.001" />
                <tip x="0.02" y="0" z="0.05" />
            </crack>
        </cracks>
        <boundaries>
            <traction name="left" mk="1" face="xmin" x="-1e6" units_comment="Pa">
                <profile type="step" start="0" />
            </traction>
            <traction name="right" mk="1" face="xmax" x="1e6" units_comment="Pa">
                <profile type="step" start="0" />
            </traction>
        </boundaries>
    </casedef>
    <execution>
        <parameters>
            <parameter key="TimeMax" value="5e-5" units_comment="s" />
            <parameter key="TimeOut" value="1e-6" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="initiation" quantity="first_fracture_time" value="11e-6" tolerance="0.20" units_comment="s" source="paper 3.3 (two-wave Freund estimate 10.7 us); issue: within 20 %" />
    </validation>
</case>
