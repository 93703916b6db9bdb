<?xml version="1.0" encoding="UTF-8"?>
<!-- P-wave along a strip: rollers (z fixed) on the top and bottom faces make the
     strip a uniaxial-strain bar, so a velocity ramp on the left end sends a
     longitudinal wave at c_L = sqrt((lambda + 2 mu)/rho) (plane strain).
     Two probes 0.2 m apart time its arrival (reference.csv). -->
<case name="PWave">
    <casedef>
        <vars>
            <var name="dp" value="1e-3" units_comment="m" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.01" />
                <pointmax x="0.41" y="0" z="0.05" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.4" y="0" z="0.04" />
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
        <boundaries>
            <velocity name="piston" mk="1" face="xmin" x="0.1" units_comment="m/s">
                <profile type="ramp" start="0" duration="5e-6" />
            </velocity>
            <fixed name="bottom" mk="1" face="zmin" components="z" />
            <fixed name="top" mk="1" face="zmax" components="z" />
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="0">
                <probe name="x100" x="0.1" y="0" z="0.02" />
                <probe name="x300" x="0.3" y="0" z="0.02" />
            </probes>
        </special>
        <parameters>
            <parameter key="TimeMax" value="6.5e-5" units_comment="s" comment="the front reaches x = 0.3 m at 5.0e-5 s" />
            <parameter key="TimeOut" value="1e-5" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
</case>
