<?xml version="1.0" encoding="UTF-8"?>
<!-- Uniaxial tension of a free plate: traction sigma0 on the left and right ends,
     top and bottom free. The interior must carry sxx = sigma0, szz = sxz = 0, and
     the interior strain field must give back E and nu (reference.csv). -->
<case name="Uniaxial">
    <casedef>
        <vars>
            <var name="dp" value="2.5e-3" units_comment="m" />
            <var name="nu" value="0.3" />
            <var name="model" value="plane_strain" comment="plane_strain or plane_stress" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.01" />
                <pointmax x="0.21" y="0" z="0.11" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.2" y="0" z="0.1" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="m" E="1e9" nu="${nu}" rho="1000" model="${model}" thickness="1" />
        </materials>
        <solids>
            <solid mk="1" material="m" />
        </solids>
        <boundaries>
            <traction name="left" mk="1" face="xmin" x="-1e5" units_comment="Pa" />
            <traction name="right" mk="1" face="xmax" x="1e5" units_comment="Pa" />
        </boundaries>
    </casedef>
    <execution>
        <special>
            <relaxation coefficient="adaptive" tolerance="1e-6" check_every="50" />
            <probes interval="1e-4">
                <probe name="centre" x="0.1" y="0" z="0.05" />
            </probes>
        </special>
        <parameters>
            <parameter key="TimeMax" value="0.05" units_comment="s" />
            <parameter key="TimeOut" value="0.01" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
</case>
