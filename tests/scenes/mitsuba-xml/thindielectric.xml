<!-- bsdf thindielectric: a BK7 pane (the defaults) turned towards the light, and a tinted
     "diamond" pane seen edge-on at 60°, in front of a diffuse cube. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="cube" id="Back">
        <transform name="to_world"><scale value="0.4"/><translate y="0.4" z="-1"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.8"/></bsdf>
    </shape>
    <shape type="rectangle" id="Pane">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate x="1" angle="-30"/>
            <translate x="-0.5" y="0.6" z="0.8"/>
        </transform>
        <bsdf type="thindielectric"/>
    </shape>
    <shape type="rectangle" id="Diamond">
        <transform name="to_world">
            <scale value="0.5"/>
            <rotate y="1" angle="60"/>
            <translate x="0.6" y="0.6" z="0.6"/>
        </transform>
        <bsdf type="thindielectric">
            <string name="int_ior" value="diamond"/>
            <float name="ext_ior" value="1.0"/>
            <rgb name="specular_reflectance" value="0.9, 0.9, 0.6"/>
            <rgb name="specular_transmittance" value="0.7, 0.9, 1.0"/>
        </bsdf>
    </shape>
</scene>
