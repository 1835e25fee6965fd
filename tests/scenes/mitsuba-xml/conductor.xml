<!-- bsdf conductor: a perfect mirror (material none) and one with a complex IOR. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="sphere" id="Mirror">
        <point name="center" x="-0.6" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor">
            <string name="material" value="none"/>
            <rgb name="specular_reflectance" value="0.9"/>
        </bsdf>
    </shape>
    <shape type="sphere" id="Gold">
        <point name="center" x="0.6" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="conductor">
            <rgb name="eta" value="0.143, 0.374, 1.442"/>
            <rgb name="k" value="3.983, 2.385, 1.603"/>
        </bsdf>
    </shape>
</scene>
