<?xml version="1.0" encoding="UTF-8"?>
<!-- Case C (paper 3.2, Fig. 7-9): dynamic mode-I SIF under a stress wave.
     Set-up with ONE incident wave (the one Freund's solution describes): a plate
     L = 10 m long and 2H = 4 m high with an edge crack a = 5 m on its mid-plane
     (z = H = 2 m), loaded in tension on the top edge only; the bottom edge is
     free, so the wave reflected there reaches the crack at 3 t_c, t_c = H/c1.
     E = 210 GPa, nu = 0.3, rho = 8000, plane strain: c1 = 5944.5 m/s,
     t_c = 336.4 us. Load: step sigma* = 500 MPa or ramp 5 sigma* t / t_c.
     Reference: reference.csv (Freund, one wave). -->
<case name="CaseC_ramp">
    <casedef>
        <vars>
            <var name="dp" value="0.025" units_comment="m" />
            <var name="sigma" value="2.5e9" units_comment="Pa" comment="5 sigma*: the traction reached at t = t_c" />
        </vars>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.1" y="0" z="-0.1" />
                <pointmax x="10.1" y="0" z="4.1" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="10" y="0" z="4" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="steel" E="210e9" nu="0.3" rho="8000" model="plane_strain" />
        </materials>
        <solids>
            <solid mk="1" material="steel" />
        </solids>
        <cracks>
            <crack name="edge" method="RB">
                <start x="-0.1" y="0" z="2" />
                <tip x="5" y="0" z="2" />
            </crack>
        </cracks>
        <boundaries>
            <traction name="top" mk="1" face="zmax" z="${sigma}" units_comment="Pa">
                <profile type="ramp" start="0" duration="3.3641e-4" saturate="false" comment="sigma(t) = 5 sigma* t / t_c, unbounded" />
            </traction>
        </boundaries>
    </casedef>
    <execution>
        <parameters>
            <parameter key="TimeMax" value="1.0092e-3" units_comment="s" comment="3 t_c" />
            <parameter key="TimeOut" value="1.6820e-5" units_comment="s" comment="t_c / 20" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="K_I(t) Eq. 6" quantity="sif_history" crack="edge" file="freund_curve.csv" x_column="t_over_tc" y_column="ramp" x_scale="3.36445e-4" y_scale="${sigma}*0.2*1.41421356" from="1.3" to="3" norm="max" tolerance="0.05" comment="x: t_c = H / c1; y: sigma* sqrt(H), sigma* = a fifth of the traction at t_c" source="Freund, one incident wave, Duhamel integral of the step; issue: within 5 % for t/t_c in [1.3, 3]" />
        <reference name="K_I(t) sigma_n" quantity="sif_history" crack="edge" estimator="sigma_n" file="freund_curve.csv" x_column="t_over_tc" y_column="ramp" x_scale="3.36445e-4" y_scale="${sigma}*0.2*1.41421356" from="1.3" to="3" norm="max" tolerance="0.05" source="Freund, one incident wave" />
    </validation>
</case>
