<?xml version="1.0" encoding="UTF-8"?>
<!-- A <motion> wall in a coupled case: a piston (mk 20) squeezes still
     water against the end wall of a tank whose floor holds an elastic LPM
     plate (mk 1). Water 0.5 m long and h0 = 0.1 m deep; the plate, 0.12 m
     wide and 20 mm thick, is part of the floor between x = 0.24 and 0.36 m
     and is clamped over its outer 10 mm at each end (a free span of
     0.1 m). The piston waits 0.2 s, then moves D = 0.1 m to the right along
     a half cosine (mvrectsinu, phase -90 degrees) in 1.5 s and stops. The
     water then fills 0.4 m, so mass conservation and hydrostatics give the
     plate's load: before, rho0 g h0 b = 117.72 N/m over its top b = 0.12 m;
     after, rho0 g h0 L0 / (L0 - D) b = 147.15 N/m, 1.25 times as much, and
     the free surface at h1 = 0.125 m (reference.csv). The plate sits under
     the middle of the final water (x = 0.3 m), where the first sloshing
     mode of the 0.4 m tank has its node. Gauges: the force on the plate
     (Fsi.csv), its midspan deflection (probe 'mid') and the free surface
     above it (swl 'surface'). dp = 5 mm (the test's; the plate four
     particles thick). -->
<case name="PistonPlate">
    <casedef>
        <vars>
            <var name="dp" value="0.005" units_comment="m" />
            <var name="tmax" value="2.9" units_comment="s" />
            <var name="E" value="10e6" units_comment="Pa" />
            <var name="D" value="0.1" units_comment="m" comment="the piston's stroke" />
            <var name="wait" value="0.2" units_comment="s" comment="the piston starts after" />
            <var name="T" value="1.5" units_comment="s" comment="the duration of the stroke" />
            <var name="rise" value="0" units_comment="m" comment="how far the plate sticks out of the floor (the test of the contact stop: 0.005)" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="-9.81" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <hswl value="0" auto="true" units_comment="m" />
            <gamma value="7" />
            <speedsound value="20" units_comment="m/s" comment="20 sqrt(g h1) = 22 m/s; more than 100 times the piston's top speed" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.03" y="0" z="-0.04" />
                <pointmax x="0.53" y="0" z="0.3" />
            </definition>
            <commands>
                <mainlist>
                    <setmkbound mk="10" />
                    <drawbox comment="floor, three layers under z = 0, under the piston's travel too">
                        <point x="-0.015" y="0" z="-0.015" />
                        <size x="0.53" y="0" z="0.015" />
                    </drawbox>
                    <drawbox comment="end wall, three layers beyond x = 0.5 m">
                        <point x="0.5" y="0" z="0" />
                        <size x="0.015" y="0" z="0.25" />
                    </drawbox>
                    <setmkfluid mk="0" />
                    <drawbox>
                        <point x="0" y="0" z="0" />
                        <size x="0.5" y="0" z="0.1" />
                    </drawbox>
                    <setmksolid mk="1" />
                    <drawbox comment="the plate, in the floor (it replaces the floor's particles there); with rise > 0 its top sticks out of the floor, into the fluid and the piston's way">
                        <point x="0.24" y="0" z="#-0.02+${rise}" />
                        <size x="0.12" y="0" z="0.02" />
                    </drawbox>
                    <setmkbound mk="20" />
                    <drawbox comment="the piston, three layers behind x = 0">
                        <point x="-0.015" y="0" z="0" />
                        <size x="0.015" y="0" z="0.25" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <motion>
            <objreal ref="20">
                <begin mov="1" start="${wait}" />
                <mvrectsinu id="1" duration="${T}" next="2" anglesunits="degrees">
                    <freq x="#1/(2*${T})" y="0" z="0" units_comment="1/s" />
                    <ampl x="#${D}/2" y="0" z="0" units_comment="m" />
                    <phase x="-90" y="0" z="0" units_comment="degrees" />
                </mvrectsinu>
                <wait id="2" duration="100" />
            </objreal>
        </motion>
        <materials>
            <material name="plate" E="${E}" nu="0.3" rho="1200" model="plane_strain" />
        </materials>
        <solids>
            <solid mk="1" material="plate" />
        </solids>
        <boundaries>
            <fixed name="clamp_left" mk="1" components="xz">
                <region><pointmin x="0.239" z="-0.021" /><pointmax x="0.25" z="0.001" /></region>
            </fixed>
            <fixed name="clamp_right" mk="1" components="xz">
                <region><pointmin x="0.35" z="-0.021" /><pointmax x="0.361" z="0.001" /></region>
            </fixed>
        </boundaries>
    </casedef>
    <execution>
        <special>
            <probes interval="0.01">
                <probe name="mid" x="0.3" y="0" z="-0.0175" />
            </probes>
            <gauges interval="0.01">
                <swl name="surface" x="0.3" z0="0.05" z1="0.2" />
                <force name="piston" mkbound="20" />
            </gauges>
        </special>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.05" />
            <parameter key="ViscoBoundFactor" value="1" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="RhopOutMin" value="700" />
            <parameter key="RhopOutMax" value="1300" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="0.1" units_comment="s" />
        </parameters>
    </execution>
</case>
