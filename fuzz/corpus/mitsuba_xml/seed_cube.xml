<!-- shape cube: a rotated box resting on the floor (matrix form, as Bitterli's Cornell box). -->
<scene version="3.0.0">
    <include filename="inc.xml"/>
    <shape type="cube" id="Box">
        <transform name="to_world">
            <scale value="0.4"/>
            <rotate y="1" angle="30"/>
            <matrix value="1 0 0 0  0 1 0 0.4  0 0 1 0  0 0 0 1"/>
        </transform>
    </shape>
</scene>
