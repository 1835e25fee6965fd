<scene version="3.0.0">
    <include filename="../common.xml"/>
    <shape type="obj">
        <string name="filename" value="no_such_mesh.obj"/>
    </shape>
</scene>
