<!-- bsdf normalmap: a tangent-space normal map (textures/gen_normalmap.py, raw) perturbing
     the shading frame of a two-sided diffuse quad with uvs (OBJ; its back lights the floor),
     a one-sided rough conductor cube and a two-sided rough plastic pyramid without uvs (PLY:
     Mitsuba's barycentric uvs). Flat shapes: see docs/mitsuba-import.md on normal maps
     behind a smooth shading normal's horizon and one-sided backs. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <texture type="bitmap" id="bumps">
        <string name="filename" value="textures/bumps_normal.png"/>
        <boolean name="raw" value="true"/>
    </texture>
    <shape type="obj" id="Quad">
        <string name="filename" value="meshes/quad_uv.obj"/>
        <transform name="to_world">
            <scale value="0.7"/><rotate x="1" angle="-60"/><rotate y="1" angle="20"/>
            <translate x="-1.0" y="0.6" z="-0.2"/>
        </transform>
        <bsdf type="twosided">
            <bsdf type="normalmap">
                <ref name="normalmap" id="bumps"/>
                <bsdf type="diffuse"><rgb name="reflectance" value="0.8, 0.7, 0.5"/></bsdf>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="cube" id="Cube">
        <transform name="to_world">
            <scale value="0.35"/><rotate y="1" angle="35"/><translate x="0.2" y="0.35" z="0.2"/>
        </transform>
        <bsdf type="normalmap">
            <ref name="normalmap" id="bumps"/>
            <bsdf type="roughconductor">
                <string name="material" value="Au"/>
                <float name="alpha" value="0.3"/>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="ply" id="Pyramid">
        <string name="filename" value="meshes/pyramid_le.ply"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world"><scale value="0.8"/><rotate y="1" angle="-20"/><translate x="1.2"/></transform>
        <bsdf type="twosided">
            <bsdf type="normalmap">
                <ref name="normalmap" id="bumps"/>
                <bsdf type="roughplastic">
                    <rgb name="diffuse_reflectance" value="0.2, 0.5, 0.7"/>
                    <float name="alpha" value="0.2"/>
                </bsdf>
            </bsdf>
        </bsdf>
    </shape>
</scene>
