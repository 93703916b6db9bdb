<?xml version="1.0" encoding="UTF-8"?>
<!-- Circular Couette (Taylor-Couette) flow between mDBC no-slip
     cylinders: the inner cylinder (radius R1 = 1 mm, a moving wall,
     <motion> <mvrot>) turns at Omega = 1 rad/s about its axis, the outer
     one (R2 = 2 mm) is fixed, the fluid at rest at t = 0; nu = 1e-6 m^2/s,
     U = Omega R1 = 1 mm/s across the gap R2 - R1 = 1 mm (Re = 1), no
     gravity. The cylinders' surfaces are the circles r = R1 and r = R2
     between the wall particles' and the fluid's lattice sites, given as
     <boundnormal_sphere> of <special><initialize>; the inner cylinder's
     ghost nodes turn with it (0.6 rad by 0.6 s). Steady profile
     v_theta(r) = A r + B / r, A = -Omega R1^2 / (R2^2 - R1^2),
     B = Omega R1^2 R2^2 / (R2^2 - R1^2) (the slowest mode's e-folding time
     about 0.1 s). Twelve velocity gauges, at r = R1 + L/4, L/2, 3L/4 on
     four radii (v_theta: vz on the east one). dp = L/20; Boundary 1 (var
     bound) runs the same flow with DBC walls. A study, not a test: the
     table, and why the steady state drifts after about 0.5 s (the
     sheared lattice's density rise), are in docs/VALIDATION.md "mDBC
     walls". -->
<case name="TaylorCouetteMdbc">
    <casedef>
        <vars>
            <var name="tmax" value="0.6" units_comment="s: the slowest mode then at 2e-3 of its start" />
            <var name="tout" value="0.05" units_comment="s" />
            <var name="bound" value="2" comment="2: mDBC; 1: DBC (the normals left out with a warning)" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="0" units_comment="m/s^2: none (the cylinder drives the flow)" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <gamma value="7" />
            <speedsound value="0.1" units_comment="m/s" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <predefinition>
                <newvar R1="0.001" _rem="m: the inner cylinder's radius" />
                <newvar R2="0.002" _rem="m: the outer cylinder's radius" />
                <newvar W="1" _rem="rad/s: the inner cylinder's angular velocity" />
                <newvar dp0="(R2-R1)/20" _rem="m: the particle spacing (gencase --var dp0=... for others)" />
            </predefinition>
            <definition dp="#dp0" units_comment="m">
                <pointmin x="#-R2-4*dp0" y="0" z="#-R2-4*dp0" />
                <pointmax x="#R2+4*dp0" y="0" z="#R2+4*dp0" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="0" />
                    <drawcircle radius="#R2+3*dp0" comment="the outer cylinder: three layers beyond r = R2">
                        <point x="0" y="0" z="0" />
                    </drawcircle>
                    <setmkfluid mk="0" />
                    <drawcircle radius="#R2" comment="the fluid">
                        <point x="0" y="0" z="0" />
                    </drawcircle>
                    <setmkbound mk="1" comment="the turning cylinder" />
                    <drawcircle radius="#R1">
                        <point x="0" y="0" z="0" />
                    </drawcircle>
                    <setmkvoid />
                    <drawcircle radius="#R1-3*dp0" comment="its core beyond three layers left empty">
                        <point x="0" y="0" z="0" />
                    </drawcircle>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="1">
                <begin mov="1" start="0" />
                <mvrot id="1" duration="1000" anglesunits="radians">
                    <vel ang="#W" units_comment="rad/s" />
                    <axisp1 x="0" y="0" z="0" />
                    <axisp2 x="0" y="1" z="0" />
                </mvrot>
            </objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <initialize>
                <boundnormal_sphere mkbound="1" comment="the turning cylinder: the wall particles inside r = R1">
                    <center x="0" y="0" z="0" />
                    <radius v="#R1" />
                    <inside v="true" />
                </boundnormal_sphere>
                <boundnormal_sphere mkbound="0" comment="the outer cylinder: the wall particles outside r = R2">
                    <center x="0" y="0" z="0" />
                    <radius v="#R2" />
                    <inside v="false" />
                </boundnormal_sphere>
            </initialize>
            <gauges>
                <default>
                    <computedt value="0.01" units_comment="s" />
                </default>
                <velocity name="e_25"><point x="#R1+0.25*(R2-R1)" y="0" z="0" /></velocity>
                <velocity name="e_50"><point x="#R1+0.5*(R2-R1)" y="0" z="0" /></velocity>
                <velocity name="e_75"><point x="#R1+0.75*(R2-R1)" y="0" z="0" /></velocity>
                <velocity name="n_25"><point x="0" y="0" z="#R1+0.25*(R2-R1)" /></velocity>
                <velocity name="n_50"><point x="0" y="0" z="#R1+0.5*(R2-R1)" /></velocity>
                <velocity name="n_75"><point x="0" y="0" z="#R1+0.75*(R2-R1)" /></velocity>
                <velocity name="w_25"><point x="#-R1-0.25*(R2-R1)" y="0" z="0" /></velocity>
                <velocity name="w_50"><point x="#-R1-0.5*(R2-R1)" y="0" z="0" /></velocity>
                <velocity name="w_75"><point x="#-R1-0.75*(R2-R1)" y="0" z="0" /></velocity>
                <velocity name="s_25"><point x="0" y="0" z="#-R1-0.25*(R2-R1)" /></velocity>
                <velocity name="s_50"><point x="0" y="0" z="#-R1-0.5*(R2-R1)" /></velocity>
                <velocity name="s_75"><point x="0" y="0" z="#-R1-0.75*(R2-R1)" /></velocity>
            </gauges>
        </special>
        <parameters>
            <parameter key="Boundary" value="${bound}" comment="2: mDBC" />
            <parameter key="SlipMode" value="2" comment="no-slip" />
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="3" comment="laminar, without SPS" />
            <parameter key="Visco" value="1e-6" units_comment="m^2/s: the kinematic viscosity nu" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="${tout}" units_comment="s" />
        </parameters>
    </execution>
    <validation>
        <reference name="steady v_theta at mid-gap, east radius" quantity="output" output="Gauges.csv" column="e_50 vz [m/s]" statistic="mean" over_from="0.55" over_to="0.6" value="3.8889e-4" tolerance="0.05" source="A r + B / r at r = 1.5 mm: (-1/3) 1.5e-3 + (4/3) 1e-6 / 1.5e-3 = 3.8889e-4 m/s" />
    </validation>
</case>
