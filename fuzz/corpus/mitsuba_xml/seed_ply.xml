<!-- shape ply: the same quad pyramid in ascii, binary little-endian and binary big-endian. -->
<scene version="3.0.0">
    <include filename="inc.xml"/>
    <shape type="ply" id="Ascii">
        <string name="filename" value="m.ply"/>
        <transform name="to_world"><translate x="-1.2"/></transform>
    </shape>
    <shape type="ply" id="Little">
        <string name="filename" value="m.ply"/>
    </shape>
    <shape type="ply" id="Big">
        <string name="filename" value="m.ply"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world"><translate x="1.2"/></transform>
    </shape>
</scene>
