<!-- bsdf roughconductor: GGX with a complex IOR, Beckmann (the default distribution) with
     material none, and equal alpha_u/alpha_v on Mitsuba's named gold. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="sphere" id="Ggx">
        <point name="center" x="-1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.2"/>
            <rgb name="eta" value="0.2, 0.92, 1.1"/>
            <rgb name="k" value="3.9, 2.45, 2.14"/>
            <boolean name="sample_visible" value="true"/>
        </bsdf>
    </shape>
    <shape type="sphere" id="Beckmann">
        <point name="center" x="0" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor">
            <float name="alpha" value="0.05"/>
            <string name="material" value="none"/>
            <rgb name="specular_reflectance" value="0.8, 0.6, 0.4"/>
        </bsdf>
    </shape>
    <shape type="sphere" id="Isotropic">
        <point name="center" x="1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="roughconductor">
            <float name="alpha_u" value="0.3"/>
            <float name="alpha_v" value="0.3"/>
            <string name="material" value="Au"/>
        </bsdf>
    </shape>
</scene>
