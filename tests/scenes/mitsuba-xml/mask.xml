<!-- bsdf mask: rays pass through where it is clear. A tilted two-sided quad whose opacity is
     a grey bitmap (textures/gen_mask.py: opaque disk, clear ring, partly clear bars) between
     the ceiling light and the floor, so that its shadow shows how shadow rays treat it; a cube
     of constant opacity 0.4 around a one-sided rough plastic (its far faces, seen through the
     near ones from inside, are backs); an analytic sphere of opacity 0.7 around a rough
     conductor. Mitsuba's `path` blocks shadow rays at masks, counts each pass-through as a
     path vertex and weighs light samples at masks with α·pdf but BSDF samples with the nested
     pdf (docs/mitsuba-import.md, "mask"): its image then depends on the BSDF densities, so the
     microfacets are GGX, whose visible-normal density Radiant shares with Mitsuba. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="rectangle" id="Leaf">
        <transform name="to_world">
            <scale value="0.55"/><rotate x="1" angle="-50"/><rotate y="1" angle="20"/>
            <translate x="-0.9" y="0.9" z="0.6"/>
        </transform>
        <bsdf type="mask">
            <texture type="bitmap" name="opacity">
                <string name="filename" value="textures/mask_opacity.png"/>
            </texture>
            <bsdf type="twosided">
                <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.7, 0.3"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="cube" id="Crate">
        <transform name="to_world">
            <scale value="0.35"/><rotate y="1" angle="30"/><translate x="0.5" y="0.36" z="0.4"/>
        </transform>
        <bsdf type="mask">
            <float name="opacity" value="0.4"/>
            <bsdf type="roughplastic">
                <string name="distribution" value="ggx"/>
                <rgb name="diffuse_reflectance" value="0.7, 0.3, 0.2"/>
                <float name="alpha" value="0.2"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="sphere" id="Ball">
        <point name="center" x="1.3" y="0.45" z="-0.4"/>
        <float name="radius" value="0.45"/>
        <bsdf type="mask">
            <float name="opacity" value="0.7"/>
            <bsdf type="roughconductor">
                <string name="distribution" value="ggx"/>
                <string name="material" value="Cu"/>
                <float name="alpha" value="0.25"/>
            </bsdf>
        </bsdf>
    </shape>
</scene>
