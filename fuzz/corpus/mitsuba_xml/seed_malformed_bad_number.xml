<scene version="3.0.0">
    <include filename="inc.xml"/>
    <shape type="sphere">
        <float name="radius" value="0.5.1"/>
    </shape>
</scene>
