<!-- shape obj: one mesh with smooth vertex normals computed on import, one with face_normals. -->
<scene version="3.0.0">
    <include filename="inc.xml"/>
    <shape type="obj" id="Smooth">
        <string name="filename" value="m.obj"/>
        <transform name="to_world">
            <translate x="-0.8" y="0.5"/>
        </transform>
        <bsdf type="diffuse">
            <rgb name="reflectance" value="0.7, 0.3, 0.2"/>
        </bsdf>
    </shape>
    <shape type="obj" id="Faceted">
        <string name="filename" value="m.obj"/>
        <boolean name="face_normals" value="true"/>
        <transform name="to_world">
            <translate x="0.8" y="0.5"/>
        </transform>
    </shape>
</scene>
