<?xml version="1.0" encoding="UTF-8"?>
<!-- Stability suite: a 1e6 stiffness contrast between two bonded materials.
     A uniaxial-strain bar (rollers on top and bottom) of steel (E = 210 GPa,
     0 < x < 0.1 m) bonded to a soft material (E = 210 kPa, same density and nu,
     0.1 < x < 0.2 m). A velocity pulse (0.1 m/s, 15 us) on the left end sends a
     P-wave to the interface, where the impedance ratio Z2 / Z1 = 1e-3 reflects
     it almost entirely (as from a free end: compression returns as tension)
     and transmits the fraction 4 Z1 Z2 / (Z1 + Z2)^2 = 0.4 % of its energy.
     The time step is set by the steel; the soft material must neither blow up
     nor drift. -->
<case name="Contrast">
    <casedef>
        <vars>
            <var name="dp" value="1e-3" units_comment="m" />
            <var name="soft" value="210e3" units_comment="Pa" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.01" />
                <pointmax x="0.21" y="0" z="0.03" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.1" y="0" z="0.02" />
                    </drawbox>
                    <setmksolid mk="2" />
                    <drawbox>
                        <point x="0.1" y="0" z="0" />
                        <size x="0.1" y="0" z="0.02" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="steel" E="210e9" nu="0.3" rho="7800" model="plane_strain" />
            <material name="soft" E="${soft}" nu="0.3" rho="7800" model="plane_strain" />
        </materials>
        <solids>
            <solid mk="1" material="steel" />
            <solid mk="2" material="soft" />
        </solids>
        <boundaries>
            <velocity name="piston" mk="1" face="xmin" x="0.1" units_comment="m/s">
                <profile type="table">
                    <point t="0" v="0" />
                    <point t="5e-6" v="1" />
                    <point t="1e-5" v="1" />
                    <point t="1.5e-5" v="0" />
                </profile>
            </velocity>
            <fixed name="bottom" mk="1" face="zmin" components="z" />
            <fixed name="top" mk="1" face="zmax" components="z" />
            <fixed name="bottom_soft" mk="2" face="zmin" components="z" />
            <fixed name="top_soft" mk="2" face="zmax" components="z" />
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="0">
                <probe name="x050" x="0.05" y="0" z="0.01" />
            </probes>
        </special>
        <parameters>
            <parameter key="TimeMax" value="6e-5" units_comment="s" comment="the pulse reaches the interface at 17 us and is back at x = 0.05 m by 34 us" />
            <parameter key="TimeOut" value="2e-6" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
</case>
