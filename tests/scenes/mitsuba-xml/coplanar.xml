<!-- A coplanar contact: dielectric.xml's glass cube (int_ior 1.7 in "water", tinted) alone,
     resting on the floor, its bottom face in the floor's plane, under the ceiling light.
     Rendered as the limit of a gap shrinking to zero (docs/mitsuba-import.md, "Coplanar
     contacts"). Parameter block_y: the cube's centre height, 0.35 on the floor; its Mitsuba
     reference lifts it to 0.351, a gap Mitsuba's ray offsets resolve (references/generate.py;
     Mitsuba's render of the contact itself is 0.6% brighter, of a gap under 1.7e-4 0.26%
     darker). -->
<scene version="3.0.0">
    <default name="block_y" value="0.35"/>
    <include filename="common.xml"/>
    <shape type="cube" id="Block">
        <transform name="to_world">
            <scale value="0.35"/>
            <rotate y="1" angle="30"/>
            <translate x="0.6" y="$block_y" z="0"/>
        </transform>
        <bsdf type="dielectric">
            <float name="int_ior" value="1.7"/>
            <string name="ext_ior" value="water"/>
            <rgb name="specular_reflectance" value="0.9, 0.8, 0.7"/>
            <rgb name="specular_transmittance" value="0.6, 0.8, 1.0"/>
        </bsdf>
    </shape>
</scene>
