<scene version="3.0.0">
    <default name="nested" value="dielectric"/>
    <default name="shape" value="cube"/>
    <default name="file" value="../textures/bumps_normal.png"/>
    <include filename="../common.xml"/>
    <shape type="$shape">
        <bsdf type="normalmap">
            <texture type="bitmap" name="normalmap">
                <string name="filename" value="$file"/>
            </texture>
            <bsdf type="$nested"/>
        </bsdf>
    </shape>
</scene>
