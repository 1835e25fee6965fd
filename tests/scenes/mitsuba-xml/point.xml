<!-- emitter point: one by `position`, one by `to_world`, beside the ceiling light, a ball
     casting their shadows. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <emitter type="point">
        <point name="position" x="0.6" y="1.2" z="0.8"/>
        <rgb name="intensity" value="3, 2.5, 2"/>
    </emitter>
    <emitter type="point">
        <transform name="to_world">
            <translate x="-1.2" y="0.6" z="-0.4"/>
        </transform>
        <spectrum name="intensity" value="1.5"/>
    </emitter>
    <shape type="sphere" id="Ball">
        <point name="center" x="0" y="0.4" z="0"/>
        <float name="radius" value="0.4"/>
    </shape>
</scene>
