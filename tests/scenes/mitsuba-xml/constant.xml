<!-- emitter constant: a uniform sky around the shared scene. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <emitter type="constant">
        <rgb name="radiance" value="0.3, 0.4, 0.6"/>
    </emitter>
    <shape type="sphere" id="Ball">
        <point name="center" x="0" y="0.5" z="0"/>
        <float name="radius" value="0.5"/>
    </shape>
</scene>
