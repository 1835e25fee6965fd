<!-- A lit masked floor with nothing behind it (tests/tests/mitsuba_xml.rs): Mitsuba 3.9.1's path
     integrator renders it at α² of its unmasked brightness (its valid_ray rule,
     docs/mitsuba-import.md "Masks"): measured 0.1214 at α = 0.35 and 0.2505 at α = 0.5. -->
<scene version="3.0.0">
  <default name="depth" value="-1"/>
  <default name="opacity" value="0"/>
  <integrator type="path"><integer name="max_depth" value="$depth"/></integrator>
  <sensor type="perspective">
    <float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0, 1.5, 5" target="0, 0.3, 0" up="0, 1, 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="64"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/><rfilter type="box"/></film>
  </sensor>
  <shape type="rectangle"><transform name="to_world"><rotate x="1" angle="-90"/><scale value="3"/></transform>
    <bsdf type="mask"><float name="opacity" value="$opacity"/><bsdf type="diffuse"/></bsdf></shape>
  <shape type="rectangle"><transform name="to_world"><scale value="0.5"/><rotate x="1" angle="90"/><translate y="3"/></transform>
    <emitter type="area"><rgb name="radiance" value="10"/></emitter></shape>
</scene>
