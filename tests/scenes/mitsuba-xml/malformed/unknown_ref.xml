<scene version="3.0.0">
    <include filename="../common.xml"/>
    <shape type="cube">
        <ref id="NoSuchBSDF"/>
    </shape>
</scene>
