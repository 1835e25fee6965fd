<!-- emitter envmap: a 32 x 16 EXR sky with a small bright sun, turned by to_world, around the
     shared scene (whose ceiling light stays), a diffuse ball and a cube in it. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <default name="env_angle" value="60"/>
    <emitter type="envmap">
        <string name="filename" value="textures/sky.exr"/>
        <float name="scale" value="0.8"/>
        <transform name="to_world">
            <rotate y="1" angle="$env_angle"/>
            <rotate x="1" angle="10"/>
        </transform>
    </emitter>
    <shape type="sphere" id="Ball">
        <point name="center" x="0.4" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.6, 0.5"/>
        </bsdf>
    </shape>
    <shape type="cube" id="Box">
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate y="1" angle="30"/>
            <translate x="-0.7" y="0.3" z="0.3"/>
        </transform>
    </shape>
</scene>
