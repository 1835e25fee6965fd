<!-- emitters point, spot, directional and hide_emitters around the shared scene. -->
<scene version="3.0.0">
    <include filename="inc.xml"/>
    <emitter type="point">
        <point name="position" x="0.5" y="1.5" z="0.5"/>
        <rgb name="intensity" value="2, 2, 1.5"/>
    </emitter>
    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="-0.5, 2, 1" target="0, 0, 0" up="0, 1, 0"/>
        </transform>
        <float name="cutoff_angle" value="25"/>
    </emitter>
    <emitter type="directional">
        <vector name="direction" x="1" y="-2" z="0"/>
        <spectrum name="irradiance" value="0.5"/>
    </emitter>
    <shape type="sphere" id="Ball">
        <point name="center" y="0.5"/>
        <float name="radius" value="0.5"/>
    </shape>
</scene>
