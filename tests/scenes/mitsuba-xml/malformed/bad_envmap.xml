<scene version="3.0.0">
    <default name="file" value="missing.exr"/>
    <default name="scale" value="1"/>
    <include filename="../common.xml"/>
    <emitter type="envmap">
        <string name="filename" value="$file"/>
        <float name="scale" value="$scale"/>
    </emitter>
</scene>
