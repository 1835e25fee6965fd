<scene version="3.0.0">
    <shape type="cube">
        <bsdf type="diffuse">
    </shape>
</scene>
