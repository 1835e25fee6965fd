<scene version="3.0.0">
    <include filename="../common.xml"/>
    <shape type="cube">
        <bsdf type="conductor">
            <texture type="bitmap" name="specular_reflectance">
                <string name="filename" value="../textures/checker.png"/>
            </texture>
        </bsdf>
    </shape>
</scene>
