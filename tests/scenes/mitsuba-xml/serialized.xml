<!-- shape serialized: Mitsuba's zlib-compressed meshes (meshes/gen_serialized.py), versions 4
     and 3, single and double precision, the file's uvs (a checker on the pyramid), its vertex
     normals (the smooth octahedron), computed ones and face_normals, by shape_index. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="serialized" id="Pyramid">
        <string name="filename" value="meshes/meshes_v4.serialized"/>
        <transform name="to_world"><rotate y="1" angle="20"/><translate x="-1.2"/></transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/checker.png"/>
                <string name="filter_type" value="nearest"/>
                <transform name="to_uv"><scale value="3"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="serialized" id="Octahedron">
        <string name="filename" value="meshes/meshes_v4.serialized"/>
        <integer name="shape_index" value="1"/>
        <transform name="to_world"><scale value="0.45"/><translate y="0.45" z="0.3"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.7, 0.3, 0.2"/></bsdf>
    </shape>
    <shape type="serialized" id="SmoothOctahedron">
        <string name="filename" value="meshes/meshes_v3.serialized"/>
        <transform name="to_world"><scale value="0.3"/><translate x="-0.1" y="1.5" z="-0.8"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.2, 0.5, 0.7"/></bsdf>
    </shape>
    <shape type="serialized" id="FacetedPyramid">
        <string name="filename" value="meshes/meshes_v3.serialized"/>
        <integer name="shape_index" value="1"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world"><rotate y="1" angle="-30"/><translate x="1.2"/></transform>
        <bsdf type="diffuse"><rgb name="reflectance" value="0.3, 0.7, 0.3"/></bsdf>
    </shape>
</scene>
