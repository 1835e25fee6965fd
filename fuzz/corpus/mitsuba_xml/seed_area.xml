<!-- emitter area on a cube and on a one-sided card facing the camera. -->
<scene version="3.0.0">
    <include filename="inc.xml"/>
    <shape type="cube" id="GlowBox">
        <transform name="to_world"><scale value="0.2"/><translate x="-0.7" y="0.2"/></transform>
        <emitter type="area"><rgb name="radiance" value="2, 4, 8"/></emitter>
    </shape>
    <shape type="rectangle" id="Panel">
        <transform name="to_world"><scale value="0.3"/><translate x="0.7" y="0.6"/></transform>
        <emitter type="area"><spectrum name="radiance" value="3"/></emitter>
    </shape>
</scene>
