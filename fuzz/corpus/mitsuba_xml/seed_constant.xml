<!-- emitter constant: a uniform sky around the shared scene. -->
<scene version="3.0.0">
    <include filename="inc.xml"/>
    <emitter type="constant">
        <rgb name="radiance" value="0.3, 0.4, 0.6"/>
    </emitter>
    <shape type="sphere" id="Ball">
        <point name="center" y="0.5"/>
        <float name="radius" value="0.5"/>
    </shape>
</scene>
