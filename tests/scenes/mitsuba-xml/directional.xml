<!-- emitter directional: one by `direction`, one by `to_world` (its +z), beside the ceiling
     light, a cube casting their shadows. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <emitter type="directional">
        <vector name="direction" x="1" y="-2" z="-0.5"/>
        <rgb name="irradiance" value="1.5, 1.3, 1"/>
    </emitter>
    <emitter type="directional">
        <transform name="to_world">
            <lookat origin="0, 0, 0" target="-0.3, -1, 0.6" up="0, 1, 0"/>
        </transform>
        <spectrum name="irradiance" value="0.5"/>
    </emitter>
    <shape type="cube" id="Box">
        <transform name="to_world">
            <scale value="0.35"/>
            <rotate y="1" angle="30"/>
            <translate x="-0.3" y="0.35" z="0.2"/>
        </transform>
    </shape>
</scene>
