<!-- shape disk: a tilted disk on the floor side, and an emitting flipped disk facing down. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="disk" id="Plate">
        <transform name="to_world">
            <scale value="0.7"/>
            <rotate x="1" angle="-60"/>
            <translate x="-0.5" y="0.6"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.4, 0.3"/>
        </bsdf>
    </shape>
    <shape type="disk" id="Lamp">
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world">
            <scale value="0.3"/>
            <rotate x="1" angle="-90"/>
            <translate x="0.8" y="1.6" z="0.5"/>
        </transform>
        <emitter type="area">
            <rgb name="radiance" value="6, 5, 4"/>
        </emitter>
    </shape>
</scene>
