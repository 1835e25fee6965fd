<!-- bsdf roughplastic: Mitsuba's defaults (Beckmann, alpha 0.1, polypropylene in air), GGX
     with a named IOR, and a smoother nonlinear Beckmann one under water with a
     specular_reflectance. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="sphere" id="Default">
        <point name="center" x="-1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughplastic"/>
    </shape>
    <shape type="sphere" id="Ggx">
        <point name="center" x="0" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughplastic">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <rgb name="diffuse_reflectance" value="0.2, 0.4, 0.7"/>
            <string name="int_ior" value="pet"/>
            <boolean name="sample_visible" value="true"/>
        </bsdf>
    </shape>
    <shape type="sphere" id="Nonlinear">
        <point name="center" x="1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughplastic">
            <float name="alpha" value="0.05"/>
            <rgb name="diffuse_reflectance" value="0.8, 0.3, 0.2"/>
            <rgb name="specular_reflectance" value="0.8, 0.8, 0.8"/>
            <float name="int_ior" value="1.9"/>
            <string name="ext_ior" value="water"/>
            <boolean name="nonlinear" value="true"/>
        </bsdf>
    </shape>
</scene>
