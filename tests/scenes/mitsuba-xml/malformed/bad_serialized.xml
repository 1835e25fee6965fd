<scene version="3.0.0">
    <default name="file" value="truncated.serialized"/>
    <default name="index" value="0"/>
    <include filename="../common.xml"/>
    <shape type="serialized">
        <string name="filename" value="$file"/>
        <integer name="shape_index" value="$index"/>
    </shape>
</scene>
