<!-- bsdf roughdielectric: a rough BK7 ball in air with Mitsuba's defaults (Beckmann, alpha 0.1),
     and a GGX cube (alpha 0.3) of int_ior 1.7 (a float) in "water" with tinted
     specular_reflectance and specular_transmittance (rough total internal reflection at its
     faces) resting on the floor (its bottom face coplanar with it, as dielectric.xml's block),
     in front of a diffuse cube, under the ceiling light. Parameter block_y: the cube's centre
     height, 0.35 on the floor; its Mitsuba reference lifts it to 0.351
     (references/generate.py: Mitsuba renders the contact itself wrongly,
     docs/mitsuba-import.md "Coplanar contacts"). -->
<scene version="3.0.0">
    <default name="block_y" value="0.35"/>
    <include filename="common.xml"/>
    <shape type="cube" id="Back">
        <transform name="to_world"><scale value="0.4"/><translate x="0.1" y="0.4" z="-1.2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.3, 0.2"/></bsdf>
    </shape>
    <shape type="sphere" id="RoughGlass">
        <point name="center" x="-0.7" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="roughdielectric"/>
    </shape>
    <shape type="cube" id="RoughBlock">
        <transform name="to_world">
            <scale value="0.35"/>
            <rotate y="1" angle="30"/>
            <translate x="0.6" y="$block_y" z="0"/>
        </transform>
        <bsdf type="roughdielectric">
            <string name="distribution" value="ggx"/>
            <float name="alpha" value="0.3"/>
            <float name="int_ior" value="1.7"/>
            <string name="ext_ior" value="water"/>
            <rgb name="specular_reflectance" value="0.9, 0.8, 0.7"/>
            <rgb name="specular_transmittance" value="0.6, 0.8, 1.0"/>
        </bsdf>
    </shape>
</scene>
