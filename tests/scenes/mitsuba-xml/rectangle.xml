<!-- shape rectangle: a wall, and a flipped card seen from its front. -->
<scene version="3.0.0">
    <include filename="common.xml"/>
    <shape type="rectangle" id="Wall">
        <transform name="to_world">
            <translate z="-1.5" y="1"/>
        </transform>
    </shape>
    <shape type="rectangle" id="Card">
        <boolean name="flip_normals" value="true"/>
        <transform name="to_world">
            <scale value="0.4"/>
            <rotate y="1" angle="180"/>
            <translate y="0.6"/>
        </transform>
        <bsdf type="diffuse"/>
    </shape>
</scene>
