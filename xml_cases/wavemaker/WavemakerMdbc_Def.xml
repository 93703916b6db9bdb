<?xml version="1.0" encoding="UTF-8" ?>
<!-- The piston wavemaker of Wavemaker_Def.xml with mDBC walls (Boundary
     2, SlipMode 1): the flume's floor and end wall and the piston (a
     moving wall, its ghost nodes moving with it) each get their boundary
     half a dp past their outer particles (<boundnormal_plane> with <point
     auto>). The same stroke (S = 0.04 m, T = 1 s); linear wavemaker
     theory H = 0.0520 m (reference.csv). A study of whether the DBC
     walls cause the DBC piston's 13-15 % deficit: docs/VALIDATION.md
     "Piston wavemaker". -->
<case name="WavemakerMdbc">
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
            <objreal ref="10">
                <begin mov="1" start="0" />
                <mvrectsinu id="1" duration="100" anglesunits="degrees">
                    <freq x="1" y="0" z="0" units_comment="1/s" />
                    <ampl x="0.02" y="0" z="0" units_comment="metres (m)" />
                    <phase x="0" y="0" z="0" units_comment="degrees" />
                </mvrectsinu>
            </objreal>
        </motion>
    </casedef>
    <execution>
        <special>
            <initialize>
                <boundnormal_plane mkbound="0" comment="the floor (its corners with it)">
                    <onlypos><posmin x="-1" y="0" z="-1" /><posmax x="5" y="0" z="-0.0001" /></onlypos>
                    <point auto="true" />
                    <normal x="0" y="0" z="1" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="0" comment="the end wall">
                    <onlypos><posmin x="4.0001" y="0" z="0" /><posmax x="5" y="0" z="1" /></onlypos>
                    <point auto="true" />
                    <normal x="-1" y="0" z="0" />
                </boundnormal_plane>
                <boundnormal_plane mkbound="10" comment="the piston's face, moving with it">
                    <point auto="true" />
                    <normal x="1" y="0" z="0" />
                </boundnormal_plane>
            </initialize>
            <gauges>
                <default>
                    <computedt value="0.01" units_comment="s" />
                </default>
                <force name="Piston" mkbound="10" comment="the water's pressure force on the piston (per metre of width)" />
                <swl name="Swl_x080">
                    <point0 x="0.8" y="0" z="0.1" />
                    <point2 x="0.8" y="0" z="0.5" />
                </swl>
                <swl name="Swl_x120">
                    <point0 x="1.2" y="0" z="0.1" />
                    <point2 x="1.2" y="0" z="0.5" />
                </swl>
            </gauges>
        </special>
        <parameters>
            <parameter key="Boundary" value="2" comment="mDBC" />
            <parameter key="SlipMode" value="1" comment="vel=0: the walls' own velocity" />
            <parameter key="StepAlgorithm" value="1" comment="Step Algorithm 1:Verlet, 2:Symplectic (default=1)" />
            <parameter key="VerletSteps" value="40" />
            <parameter key="Kernel" value="2" comment="Wendland" />
            <parameter key="ViscoTreatment" value="1" comment="artificial" />
            <parameter key="Visco" value="0.01" />
            <parameter key="ViscoBoundFactor" value="0" comment="no viscosity between fluid and walls (free slip), usual for wave flumes" />
            <parameter key="DensityDT" value="2" comment="Fourtakas" />
            <parameter key="DensityDTvalue" value="0.1" />
            <parameter key="TimeMax" value="7.5" units_comment="seconds" />
            <parameter key="TimeOut" value="0.25" units_comment="seconds" />
        </parameters>
    </execution>
</case>
