<?xml version="1.0" encoding="UTF-8"?>
<!-- Two floating boxes collide (DualSPHysics' RigidAlgorithm 1, the
     "SPH" solid-solid interaction): no gravity, box 1 (0.1 m x 0.1 m,
     rhopbody 1000 kg/m^3, 10 kg/m) moving at +v along x, box 2 (the same
     size, 500 kg/m^3, 5 kg/m) at -v, 3 cm higher so that the blow turns
     both. Their particles meet through the SPH pair terms as a fluid meets
     a DBC wall: the densities rise by continuity as they close in, and
     the Tait pressures push them apart. No wall and no water touch them
     (the drop of water only makes it a fluid case). The pair forces are
     equal and opposite and central, so the two bodies' momentum and
     angular momentum stay at their start (5 and 0 kg m/s, 0.1 kg m^2/s
     per metre at v = 1) to rounding; the artificial viscosity takes a few
     per cent of the kinetic energy. Test
     floating_bodies_collide_and_keep_their_momentum in tests/fluid.rs,
     floating_collision_on_the_gpu_matches_the_cpu in tests/gpu_cases.rs;
     table in docs/VALIDATION.md. -->
<case name="FloatingCollision">
    <casedef>
        <vars>
            <var name="dp" value="0.01" units_comment="m" />
            <var name="v" value="1" units_comment="m/s: each box's speed towards the other" />
            <var name="tmax" value="0.12" units_comment="s" />
        </vars>
        <constantsdef>
            <gravity x="0" y="0" z="0" units_comment="m/s^2" />
            <rhop0 value="1000" units_comment="kg/m^3" />
            <gamma value="7" />
            <speedsound value="20" units_comment="m/s" />
            <hdp value="1.5" />
            <cflnumber value="0.2" />
        </constantsdef>
        <geometry>
            <definition dp="${dp}">
                <pointmin x="-0.2" y="0" z="-0.2" />
                <pointmax x="0.6" y="0" z="0.3" />
            </definition>
            <commands>
                <mainlist>
                    <setmkfluid mk="0" />
                    <drawbox comment="a drop of water, clear of the boxes">
                        <boxfill>solid</boxfill>
                        <point x="0.45" y="0" z="0.2" />
                        <size x="0.05" y="0" z="0.05" />
                    </drawbox>
                    <setmkbound mk="1" />
                    <drawbox comment="box 1">
                        <boxfill>solid</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="0.1" y="0" z="0.1" />
                    </drawbox>
                    <setmkbound mk="2" />
                    <drawbox comment="box 2">
                        <boxfill>solid</boxfill>
                        <point x="0.2" y="0" z="0.03" />
                        <size x="0.1" y="0" z="0.1" />
                    </drawbox>
                </mainlist>
            </commands>
        </geometry>
        <floatings>
            <floating mkbound="1" rhopbody="1000">
                <velini x="${v}" y="0" z="0" />
            </floating>
            <floating mkbound="2" rhopbody="500">
                <velini x="#-${v}" y="0" z="0" />
            </floating>
        </floatings>
    </casedef>
    <execution>
        <parameters>
            <parameter key="StepAlgorithm" value="2" comment="symplectic" />
            <parameter key="Kernel" value="2" comment="wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.05" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="RigidAlgorithm" value="1" comment="SPH solid-solid interaction" />
            <parameter key="TimeMax" value="${tmax}" units_comment="s" />
            <parameter key="TimeOut" value="0.005" units_comment="s" />
        </parameters>
    </execution>
</case>
