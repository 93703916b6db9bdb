<?xml version="1.0" encoding="UTF-8"?>
<!-- Case F with the crack (paper 3.4.2.2, Fig. 21-24): the plate of
     Rahimi_Def.xml with a vertical initial crack (remove-bonds) 1.8 mm long up
     from the bottom face at mid-span. The plate fails by the SIF criterion
     (K_IC = 16345.7 Pa m^0.5, the paper's; sigma_uts = 0.1 MPa, below the
     crack-tip threshold K_IC / (0.951 sqrt(pi Dp)) at every resolution, so K
     governs). Assumption (the paper gives no sigma_uts): only a band 10 mm wide
     around the crack (mk 2) is breakable; the rest of the plate (mk 1) is
     elastic, as with Rahimi's critical stretch of 0.1, which intact material
     does not reach here. Paper: complete failure at about 27 ms (SPH-PD about
     30 ms); the test asks for 20-35 ms.

     The flawless case as a reference: a water column 100 mm
     wide and 140 mm high, held by two fixed walls, rests on a flexible plate
     4 mm thick spanning the 100 mm between the walls and clamped under them
     (5 mm at each end, both components fixed). Water: rho 1000, nu 1e-6 m^2/s
     (laminar + SPS), c0 = 60 m/s (the paper's, from Rahimi). Plate: E = 10 MPa,
     nu = 0.35, rho = 1200, plane stress. Released at rest with the hydrostatic
     density, the water loads the plate suddenly with 1373.4 Pa: the plate
     deflects, reaches its first peak (paper about 40 ms; a one-degree-of-
     freedom estimate with added mass and membrane stiffening 36 ms, 6.6 mm)
     and rebounds. The flawless plate has no failure criterion (the paper checks
     the coupling with it). Gauge: vertical deflection of the middle lower
     point (probe 'mid_low', Fig. 24). Paper resolutions Dp = 0.25 and
     0.125 mm; the test runs Dp = 1 mm with c0 = 20 m/s (var c0), which keeps
     c0 > 10 |v| here. The cracked plate: RahimiCrack_Def.xml. -->
<case name="RahimiCrack">
    <casedef>
        <vars>
            <var name="dp" value="0.25e-3" units_comment="m" comment="paper: 0.25e-3 and 0.125e-3" />
            <var name="step" value="2" comment="StepAlgorithm: 2 symplectic (fluid plus solid momentum to rounding), 1 Verlet (VerletSteps 40: one interaction a step, each fluid step at most one solid step, momentum conserved only between Euler steps; docs/VALIDATION.md, Verlet in coupled cases)" />
            <var name="c0" value="60" units_comment="m/s" comment="paper and Rahimi: 60" />
            <var name="tmax" value="0.04" units_comment="s" />
            <var name="tout" value="1e-3" units_comment="s" comment="snapshot interval: the resolution of the complete-failure time" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsound value="${c0}" units_comment="m/s" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.01" y="0" z="-0.03" />
                <pointmax x="0.11" y="0" z="0.17" />
            </definition>
            <commands>
                <mainlist>
                    <setmksolid mk="1" />
                    <drawbox comment="the plate, clamped under the walls (x &lt; 0 and x &gt; 0.1)">
                        <point x="-0.005" y="0" z="-0.004" />
                        <size x="0.11" y="0" z="0.004" />
                    </drawbox>
                    <setmksolid mk="2" />
                    <drawbox comment="the breakable band around the crack">
                        <point x="0.045" y="0" z="-0.004" />
                        <size x="0.01" y="0" z="0.004" />
                    </drawbox>
                    <setmkbound mk="10" />
                    <drawbox comment="left wall">
                        <point x="-0.005" y="0" z="0" />
                        <size x="0.005" y="0" z="0.16" />
                    </drawbox>
                    <drawbox comment="right wall">
                        <point x="0.1" y="0" z="0" />
                        <size x="0.005" y="0" z="0.16" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.1" y="0" z="0.14" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <materials>
            <material name="plate" E="10e6" nu="0.35" rho="1200" model="plane_stress" />
            <material name="plate_band" E="10e6" nu="0.35" rho="1200" model="plane_stress" sigma_uts="1e5" K_IC="16345.7" criterion="sif" units_comment="Pa, -, kg/m^3, -, Pa, Pa m^0.5" />
        </materials>
        <solids>
            <solid mk="1" material="plate" />
            <solid mk="2" material="plate_band" />
        </solids>
        <cracks>
            <crack name="notch" method="RB">
                <start x="0.05" y="0" z="-0.005" />
                <tip x="0.05" y="0" z="-0.0022" />
            </crack>
        </cracks>
        <boundaries>
            <fixed name="clamp_left" components="xz">
                <region><pointmin x="-0.006" z="-0.005" /><pointmax x="0" z="0.001" /></region>
            </fixed>
            <fixed name="clamp_right" components="xz">
                <region><pointmin x="0.1" z="-0.005" /><pointmax x="0.106" z="0.001" /></region>
            </fixed>
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="2e-4">
                <probe name="mid_low" x="0.05" y="0" z="-0.004" />
            </probes>
            <gauges interval="2e-4">
                <pressure name="p_plate" x="0.05" y="0" z="0.003" />
            </gauges>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="${step}" comment="2 symplectic, 1 Verlet" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="2" comment="laminar+sps" />
            <parameter key="Visco" value="1e-6" units_comment="m^2/s" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RhopOutMin" value="700" />
            <parameter key="RhopOutMax" value="1300" />
            <parameter key="PartsOutMax" value="1" comment="the water drains through the broken plate" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="${tout}" units_comment="s" />
            <parameter key="DtSafety" value="0.8" />
        </parameters>
    </execution>
    <validation>
        <reference name="complete failure" quantity="separation_time" boundary="clamp_right" x="0.02" z="-0.002" value="0.027" tolerance="0.3" source="paper 3.4.2.2: complete failure at about 27 ms (SPH-PD 30 ms); issue: 20-35 ms. The left half has no path of intact bonds left to the right clamp; resolution TimeOut" />
        <reference name="first failure" quantity="first_fracture_time" value="0.027" source="the crack-front particle's K_I reaches K_IC; reported beside the paper's complete failure (no tolerance: the paper gives no initiation time)" />
    </validation>
</case>
