<?xml version="1.0" encoding="UTF-8"?>
<!-- Extreme load: a plate of the case-B rock (sigma_UTS = 3.44 MPa, K_IC = 1 MPa
     sqrt(m)) pulled by a sudden traction of 10 x sigma_UTS on both ends for
     20 us (a load pulse: a traction that stays on keeps accelerating the pieces
     it tore off). The plate shatters; the run must finish without NaN, and once
     the pulse is over the kinetic plus strain energy must not grow (broken bonds
     dissipate energy, they never create it). -->
<case name="Overload">
    <casedef>
        <vars>
            <var name="dp" value="5e-3" units_comment="m" />
            <var name="load" value="34.4e6" units_comment="Pa" comment="10 x sigma_UTS" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.05" y="0" z="-0.05" />
                <pointmax x="0.25" y="0" z="0.15" />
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
            <material name="rock" E="29.7e9" nu="0.3" rho="2700" model="plane_strain" sigma_uts="3.44e6" K_IC="1e6" />
        </materials>
        <solids>
            <solid mk="1" material="rock" />
        </solids>
        <boundaries>
            <traction name="left" mk="1" face="xmin" x="-${load}">
                <profile type="table">
                    <point t="0" v="1" />
                    <point t="2e-5" v="1" />
                    <point t="2.1e-5" v="0" />
                </profile>
            </traction>
            <traction name="right" mk="1" face="xmax" x="${load}">
                <profile type="table">
                    <point t="0" v="1" />
                    <point t="2e-5" v="1" />
                    <point t="2.1e-5" v="0" />
                </profile>
            </traction>
        </boundaries>
    </casedef>
    <execution>
        <parameters>
            <parameter key="TimeMax" value="2e-4" units_comment="s" comment="about 4 transits of the P wave" />
            <parameter key="TimeOut" value="1e-5" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
</case>
