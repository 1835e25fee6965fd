<!-- bsdf plastic: Mitsuba's defaults (white polypropylene in air), the documentation's shiny
     example (int_ior 1.9), and a nonlinear one with named IORs and a specular_reflectance. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="sphere" id="Default">
        <point name="center" x="-1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="plastic"/>
    </shape>
    <shape type="sphere" id="Shiny">
        <point name="center" x="0" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.1, 0.27, 0.36"/>
            <float name="int_ior" value="1.9"/>
        </bsdf>
    </shape>
    <shape type="sphere" id="Nonlinear">
        <point name="center" x="1" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
        <bsdf type="plastic">
            <rgb name="diffuse_reflectance" value="0.8, 0.3, 0.2"/>
            <rgb name="specular_reflectance" value="0.7, 0.8, 0.9"/>
            <string name="int_ior" value="bk7"/>
            <string name="ext_ior" value="vacuum"/>
            <boolean name="nonlinear" value="true"/>
        </bsdf>
    </shape>
</scene>
