<!-- shape sphere: one by center and radius, one by to_world, one emitting from inside out. -->
<scene version="3.0.0">
    <include filename="inc.xml"/>
    <shape type="sphere" id="Ball">
        <point name="center" x="-0.8" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
    </shape>
    <shape type="sphere" id="Scaled">
        <transform name="to_world">
            <scale value="0.3"/>
            <translate x="0.8" y="0.3"/>
        </transform>
    </shape>
    <shape type="sphere" id="Glow">
        <point name="center" value="0, 1.8, -0.5"/>
        <float name="radius" value="0.1"/>
        <emitter type="area">
            <rgb name="radiance" value="5"/>
        </emitter>
    </shape>
</scene>
