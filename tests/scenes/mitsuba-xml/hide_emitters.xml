<!-- integrator path with hide_emitters: the glowing ball and the background seen directly are
     black, the light they cast on the floor is not (nor a point light's). -->
<scene version="3.0.0">
    <default name="hide_emitters" value="true"/>
    <include filename="common.xml"/>
    <shape type="sphere" id="Glow">
        <point name="center" value="0.3, 0.6, 0"/>
        <float name="radius" value="0.3"/>
        <emitter type="area">
            <rgb name="radiance" value="4, 3, 2"/>
        </emitter>
    </shape>
    <emitter type="constant">
        <rgb name="radiance" value="0.3, 0.4, 0.5"/>
    </emitter>
    <emitter type="point">
        <point name="position" x="-0.8" y="1" z="0.6"/>
        <rgb name="intensity" value="2"/>
    </emitter>
</scene>
