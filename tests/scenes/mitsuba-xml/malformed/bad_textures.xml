<scene version="3.0.0">
    <default name="file" value="corrupt.png"/>
    <default name="wrap" value="repeat"/>
    <include filename="../common.xml"/>
    <shape type="cube">
        <bsdf type="diffuse">
            <texture type="bitmap" name="reflectance">
                <string name="filename" value="$file"/>
                <string name="wrap_mode" value="$wrap"/>
            </texture>
        </bsdf>
    </shape>
</scene>
