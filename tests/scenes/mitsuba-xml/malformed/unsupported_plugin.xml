<scene version="3.0.0">
    <include filename="../common.xml"/>
    <shape type="sphere">
        <bsdf type="pplastic">
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
</scene>
