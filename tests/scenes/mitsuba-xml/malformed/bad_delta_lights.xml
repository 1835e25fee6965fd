<scene version="3.0.0">
    <default name="cutoff" value="0"/>
    <default name="intensity" value="1"/>
    <include filename="../common.xml"/>
    <emitter type="spot">
        <float name="cutoff_angle" value="$cutoff"/>
        <rgb name="intensity" value="$intensity"/>
    </emitter>
    <emitter type="point">
        <rgb name="intensity" value="2"/>
    </emitter>
</scene>
