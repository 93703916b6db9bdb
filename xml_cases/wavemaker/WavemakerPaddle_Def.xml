<?xml version="1.0" encoding="UTF-8" ?>
<!-- The flume of WavemakerDamping_Def.xml (water 0.3 m deep, damping zone
     from x = 2.6 m before the end wall, gauges every 0.1 m over x = 0.6-1.6 m)
     with its piston driven by DualSPHysics' wave paddle
     (<special><wavepaddles><piston>; the piston's group an <objreal> with an
     <mvnull>, as DualSPHysics asks), regular waves of first order, period
     T = 1 s and the height H = 0.05196 m that linear wavemaker theory
     (Biesel) gives for the stroke 0.04 m: the paddle repeats the
     mvrectsinu piston's motion, A = 0.02 m (gencase prints k, L and the
     stroke). Test wave_paddle_piston_moves_as_biesel_asks_and_makes_the_
     mvrectsinu_waves in tests/fluid.rs; docs/VALIDATION.md "Wave paddles". -->
<case name="WavemakerPaddle">
    <casedef>
        <constantsdef>
            <lattice bound="1" fluid="1" />
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0" auto="true" units_comment="metres (m)" />
            <gamma value="7" />
            <speedsystem value="0" auto="true" />
            <coefsound value="20" />
            <speedsound value="0" auto="true" />
            <coefh value="1.0" comment="h = coefh sqrt(2 dp^2) in 2D" />
            <cflnumber value="0.2" />
            <h value="0" auto="true" units_comment="metres (m)" />
            <b value="0" auto="true" units_comment="Pascal (Pa)" />
            <massbound value="0" auto="true" units_comment="kg" />
            <massfluid value="0" auto="true" units_comment="kg" />
        </constantsdef>
        <mkconfig boundcount="240" fluidcount="9" />
        <geometry>
            <predefinition>
                <newvar redumax="40" _rem="the zone's largest reduction rate, 1/s (gencase --var redumax=0: no damping, the same file for the comparison)" />
            </predefinition>
            <definition dp="0.02" units_comment="metres (m)">
                <pointmin x="-0.3" y="0" z="-0.2" />
                <pointmax x="4.2" y="0" z="0.7" />
            </definition>
            <commands>
                <mainlist>
                    <setshapemode>actual | bound</setshapemode>
                    <setdrawmode mode="full" />
                    <setmkfluid mk="0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="0" y="-1" z="0" />
                        <size x="4" y="2" z="0.3" />
                    </drawbox>
                    <setmkbound mk="0" comment="the flume: floor (under the piston's travel too) and end wall, faces at z = 0 and x = 4 m" />
                    <drawbox>
                        <boxfill>bottom | right</boxfill>
                        <point x="-0.2" y="-1" z="#-Dp" />
                        <size x="#4.2+2*Dp" y="2" z="#0.6+Dp" />
                        <layers vdp="0,1,2" />
                    </drawbox>
                    <setmkbound mk="10" comment="the piston: three layers behind x = 0" />
                    <drawbox>
                        <boxfill>solid</boxfill>
                        <point x="#-3*Dp" y="-1" z="0" />
                        <size x="#3*Dp" y="2" z="0.5" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="10" comment="the piston: a moving group, driven by the paddle below (DualSPHysics: mvnull)">
                <begin mov="1" start="0" />
                <mvnull id="1" />
            </objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <wavepaddles>
                <piston>
                    <mkbound value="10" comment="the piston's group" />
                    <waveorder value="1" comment="first order (2 is refused: docs/VALIDATION.md)" />
                    <start value="0" units_comment="s" />
                    <duration value="0" comment="0: to the end of the run" />
                    <depth value="0.3" units_comment="m" />
                    <pistondir x="1" y="0" z="0" />
                    <waveheight value="0.0519564304" units_comment="m: Biesel's H for the stroke 0.04 m of the mvrectsinu piston" />
                    <waveperiod value="1" units_comment="s" />
                    <phase value="0" />
                    <ramp value="0" comment="periods of the initial ramp" />
                </piston>
            </wavepaddles>
            <gauges>
                <default>
                    <computedt value="0.01" units_comment="s" />
                </default>
                <force name="Piston" mkbound="10" comment="the water's pressure force on the piston (per metre of width)" />
                <swl name="Swl_x060">
                    <point0 x="0.6" y="0" z="0.1" />
                    <point2 x="0.6" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x070">
                    <point0 x="0.7" y="0" z="0.1" />
                    <point2 x="0.7" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x080">
                    <point0 x="0.8" y="0" z="0.1" />
                    <point2 x="0.8" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x090">
                    <point0 x="0.9" y="0" z="0.1" />
                    <point2 x="0.9" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x100">
                    <point0 x="1.0" y="0" z="0.1" />
                    <point2 x="1.0" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x110">
                    <point0 x="1.1" y="0" z="0.1" />
                    <point2 x="1.1" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x120">
                    <point0 x="1.2" y="0" z="0.1" />
                    <point2 x="1.2" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x130">
                    <point0 x="1.3" y="0" z="0.1" />
                    <point2 x="1.3" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x140">
                    <point0 x="1.4" y="0" z="0.1" />
                    <point2 x="1.4" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x150">
                    <point0 x="1.5" y="0" z="0.1" />
                    <point2 x="1.5" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x160">
                    <point0 x="1.6" y="0" z="0.1" />
                    <point2 x="1.6" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x380" comment="inside the zone, 0.2 m before the end wall (an antinode of the standing wave without the zone)">
                    <point0 x="3.8" y="0" z="0.1" />
                    <point2 x="3.8" y="0" z="0.5" />
                </swl>
            </gauges>
            <damping>
                <dampingzone comment="one wave length before the end wall, and past it">
                    <limitmin x="2.6" y="0" z="0" comment="where the reduction starts from nothing" />
                    <limitmax x="4.0" y="0" z="0" comment="where the largest reduction is reached" />
                    <overlimit value="1" comment="the largest reduction goes on 1 m past limitmax" />
                    <redumax value="#redumax" comment="largest reduction rate, 1/s (DualSPHysics' default 10)" />
                    <factorxyz x="1" y="1" z="1" />
                </dampingzone>
            </damping>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="1" comment="Step Algorithm 1:Verlet, 2:Symplectic (default=1)" />
            <parameter key="VerletSteps" value="40" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.01" />
            <parameter key="ViscoBoundFactor" value="0" comment="no viscosity between fluid and walls (free slip), usual for wave flumes" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="TimeMax" value="10.5" units_comment="seconds" />
            <parameter key="TimeOut" value="0.5" units_comment="seconds" />
        </parameters>
    </execution>
</case>
