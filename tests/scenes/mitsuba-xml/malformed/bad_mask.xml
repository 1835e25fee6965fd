<scene version="3.0.0">
    <default name="opacity" value="0.25"/>
    <default name="which" value="constant"/>
    <default name="file" value="../textures/mask_opacity.png"/>
    <include filename="../common.xml"/>
    <shape type="cube">
        <ref id="$which"/>
    </shape>
    <bsdf type="mask" id="constant"><float name="opacity" value="$opacity"/>
        <bsdf type="diffuse"/>
    </bsdf>
    <bsdf type="mask" id="textured">
        <texture type="bitmap" name="opacity">
            <string name="filename" value="$file"/>
        </texture>
        <bsdf type="diffuse"/>
    </bsdf>
    <bsdf type="mask" id="bare">
        <float name="opacity" value="0.5"/>
    </bsdf>
</scene>
