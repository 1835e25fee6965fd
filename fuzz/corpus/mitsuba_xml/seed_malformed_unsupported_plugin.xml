<scene version="3.0.0">
    <include filename="inc.xml"/>
    <shape type="sphere">
        <bsdf type="roughplastic">
            <float name="alpha" value="0.1"/>
        </bsdf>
    </shape>
</scene>
