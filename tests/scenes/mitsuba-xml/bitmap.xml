<!-- texture bitmap as a diffuse reflectance: PNG and JPEG, bilinear and nearest, the three
     wrap modes and to_uv, on a sphere, a cube, a rectangle, an OBJ with vt and a PLY with s/t,
     nested, by reference and inside twosided. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <texture type="bitmap" id="checker">
        <string name="filename" value="textures/checker.png"/>
        <string name="filter_type" value="nearest"/>
        <transform name="to_uv"><scale x="2" y="3"/></transform>
    </texture>
    <shape type="sphere" id="Sphere">
        <point name="center" x="-1.1" y="0.45" z="0.2"/>
        <float name="radius" value="0.45"/>
        <bsdf type="twosided">
            <bsdf type="diffuse">
                <texture type="bitmap" name="reflectance">
                    <string name="filename" value="textures/gradient.jpg"/>
                </texture>
            </bsdf>
        </bsdf>
    </shape>
    <shape type="cube" id="Cube">
        <transform name="to_world">
            <scale value="0.35"/><rotate y="1" angle="30"/><translate x="0" y="0.35"/>
        </transform>
        <bsdf type="diffuse"><ref name="reflectance" id="checker"/></bsdf>
    </shape>
    <shape type="rectangle" id="Backdrop">
        <transform name="to_world">
            <scale x="0.5" y="0.6"/><rotate y="1" angle="-25"/><translate x="1.2" y="0.6" z="-0.3"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/checker.png"/>
                <string name="wrap_mode" value="mirror"/>
                <transform name="to_uv"><scale x="1.5"/><translate x="-0.25"/></transform>
            </texture>
        </bsdf>
    </shape>
    <shape type="obj" id="Quad">
        <string name="filename" value="meshes/quad_uv.obj"/>
        <transform name="to_world">
            <scale value="0.35"/><translate x="-0.2" y="1.3" z="-0.8"/>
        </transform>
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="textures/gradient.jpg"/>
                <string name="wrap_mode" value="clamp"/>
            </texture>
        </bsdf>
    </shape>
    <shape type="ply" id="Triangle">
        <string name="filename" value="meshes/tri_uv.ply"/>
        <transform name="to_world">
            <scale value="0.3"/><translate x="0.75" y="1.35" z="-0.6"/>
        </transform>
        <bsdf type="diffuse"><ref name="reflectance" id="checker"/></bsdf>
    </shape>
</scene>
