<!-- emitter spot: one aimed by to_world with its cutoff and beam width, one with Mitsuba's
     defaults (20°, beam 3/4 of it), their falloff rings on the floor, beside the ceiling
     light. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="-0.5, 2.2, 1" target="-0.6, 0, 0.3" up="0, 0, 1"/>
        </transform>
        <rgb name="intensity" value="12, 10, 7"/>
        <float name="cutoff_angle" value="30"/>
        <float name="beam_width" value="12"/>
    </emitter>
    <emitter type="spot">
        <transform name="to_world">
            <lookat origin="1.2, 1.5, 1.5" target="1, 0, 0.5" up="0, 1, 0"/>
        </transform>
        <rgb name="intensity" value="6, 8, 12"/>
    </emitter>
</scene>
