<?xml version="1.0"?>
<!--
  ftac747: the project's Boeing 747-100/200 truth airframe for JSBSim 1.3.

  Cruise configuration only (flaps, gear and speedbrakes are not modelled). What sets it apart
  from the JSBSim package's B747 is the pitch control layout of the paper it serves: an inner
  elevator, an outer elevator and a movable stabilizer, each its own <actuator>, each with a
  fault stage (gain, bias) in front of it, plus a throttle actuator per engine behind a
  thrust-demand fault stage. Everything a simulation writes lives under ftac/...; see
  cosim/jsbsim_plant.py for how the plant drives it.

  Units: JSBSim's (ft, lbf, slug, rad) inside functions; the pitch-control properties are in
  degrees and newtons so that they match cosim.plant's actuator vector.
  Sign convention: positive surface deflection = trailing edge down = nose-down moment.

  Sources of the numbers (cited again next to each value):
    [B747]  the airframe data of the JSBSim package's B747 model (jsbsim/aircraft/B747/B747.xml),
            itself built from public data; aerodynamic coefficients, inertias, geometry.
    [SPEC]  the project's technical brief, section 3: S = 511 m2, cbar = 8.324 m (Etkin & Reid,
            Nelson App. B), Iyy = 33.1e6 slug ft2 (Heffley et al., NASA CR-2144), stabilizer
            derivatives dCm/dih = -2.7, dCL/dih = 0.70 per rad (Roskam, 747-200), dCL/dq = 5.0 and
            CL_alphadot = 7.0 per rad (Heffley; Roskam), mass 3.0e5 kg (calibrated for the paper's
            trim alpha).
    [LIM]   aircraft/actuator_limits.py (travel, rate and lag of the pitch actuators); a test
            checks that the numbers below agree with it.
    [PAPER] the paper's thrust-line inclination, 0.0436 = sin(2.5 deg) (its Eq. 4).
-->
<fdm_config name="ftac747" version="2.0" release="BETA"
    xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
    xsi:noNamespaceSchemaLocation="http://jsbsim.sourceforge.net/JSBSim.xsd">

  <fileheader>
    <author> ftac project </author>
    <filecreationdate> 2026-12-13 </filecreationdate>
    <version> 1.0 </version>
    <description> Boeing 747-100/200, cruise, split pitch controls with fault stages </description>
    <license licenseName="MIT" licenseURL="https://opensource.org/licenses/MIT"/>
  </fileheader>

  <metrics>
    <wingarea unit="FT2"> 5500.0 </wingarea>     <!-- [SPEC] 511 m2 -->
    <wingspan unit="FT"> 195.68 </wingspan>      <!-- 59.64 m, 747-100/200 (Nelson App. B) -->
    <chord unit="FT"> 27.31 </chord>             <!-- [SPEC] 8.324 m; same as [B747] -->
    <htailarea unit="FT2"> 1469.6 </htailarea>   <!-- [B747] -->
    <htailarm unit="FT"> 106.6 </htailarm>       <!-- [B747] -->
    <vtailarea unit="FT2"> 829.5 </vtailarea>    <!-- [B747] -->
    <vtailarm unit="FT"> 0.0 </vtailarm>         <!-- [B747] -->
    <!-- [B747]: aerodynamic reference point 50 in aft of the CG, which with Cm_alpha = -0.7
         about it gives about -1.4 per rad about the CG (the paper's polynomial: -1.46). -->
    <location name="AERORP" unit="IN">
      <x> 1377.0 </x> <y> 0.0 </y> <z> -24.0 </z>
    </location>
    <location name="EYEPOINT" unit="IN">
      <x> 308.0 </x> <y> -21.0 </y> <z> 138.0 </z>
    </location>
    <location name="VRP" unit="IN">
      <x> 1327.0 </x> <y> 0.0 </y> <z> -24.0 </z>
    </location>
  </metrics>

  <!--
    Mass properties. Total 3.0e5 kg = 661,386.8 lb [SPEC]; inertias about the CG
    Ixx 18.2e6, Iyy 33.1e6, Izz 49.7e6, Ixz 0.97e6 slug ft2 [B747] (Heffley's cruise values).
    The total is split so that the plant can perturb mass and Iyy independently (paper Eq. 17)
    through writable point-mass weights, without moving the CG:
      * "ballast-cg" sits at the CG: changing its weight changes the mass only;
      * "inertia-fwd" and "inertia-aft" sit 100 ft ahead of and behind the CG: together they
        carry half of Iyy (and the same amount of Izz) at the nominal weights; changing both by
        the same amount changes Iyy (and Izz), the ballast compensates the mass.
    Nominal weights: 2 x 26,624.03 lb = 0.5 * Iyy * g / L^2 with L = 100 ft; ballast
    357,317.42 lb (room for -50 % mass together with +50 % Iyy); fuel 40,000 lb (frozen by the
    plant, so the mass stays constant as in the paper); empty weight = the rest.
    Base inertias below are the totals minus the dumbbell's share (16.55e6 slug ft2 in Iyy and
    Izz).
  -->
  <mass_balance negated_crossproduct_inertia="true">
    <ixx unit="SLUG*FT2"> 1.82e+07 </ixx>     <!-- [B747] -->
    <iyy unit="SLUG*FT2"> 1.655e+07 </iyy>    <!-- 33.1e6 [SPEC, B747] minus 16.55e6 -->
    <izz unit="SLUG*FT2"> 3.315e+07 </izz>    <!-- 49.7e6 [B747] minus 16.55e6 -->
    <ixy unit="SLUG*FT2"> 0.0 </ixy>
    <ixz unit="SLUG*FT2"> -970000.0 </ixz>    <!-- [B747] -->
    <iyz unit="SLUG*FT2"> 0.0 </iyz>
    <emptywt unit="LBS"> 210821.32 </emptywt>
    <location name="CG" unit="IN">
      <x> 1327.0 </x> <y> 0.0 </y> <z> -24.0 </z>   <!-- [B747] -->
    </location>
    <pointmass name="ballast-cg">
      <weight unit="LBS"> 357317.42 </weight>
      <location unit="IN"> <x> 1327.0 </x> <y> 0.0 </y> <z> -24.0 </z> </location>
    </pointmass>
    <pointmass name="inertia-fwd">
      <weight unit="LBS"> 26624.03 </weight>
      <location unit="IN"> <x> 127.0 </x> <y> 0.0 </y> <z> -24.0 </z> </location>
    </pointmass>
    <pointmass name="inertia-aft">
      <weight unit="LBS"> 26624.03 </weight>
      <location unit="IN"> <x> 2527.0 </x> <y> 0.0 </y> <z> -24.0 </z> </location>
    </pointmass>
  </mass_balance>

  <!-- Landing gear, fixed (locations and spring/damper values [B747]). JSBSim needs ground
       contacts; the project only flies at altitude, where they carry no load. -->
  <ground_reactions>
    <contact type="BOGEY" name="NOSE_LG">
      <location unit="IN"> <x> 396.0 </x> <y> 0.0 </y> <z> -206.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 22000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 87302.6 </damping_coeff>
      <max_steer unit="DEG"> 5.0 </max_steer>
      <brake_group> NONE </brake_group>
    </contact>
    <contact type="BOGEY" name="LEFT_MLG">
      <location unit="IN"> <x> 1554.0 </x> <y> -216.5 </y> <z> -216.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 150000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 174605.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> LEFT </brake_group>
    </contact>
    <contact type="BOGEY" name="RIGHT_MLG">
      <location unit="IN"> <x> 1554.0 </x> <y> 216.5 </y> <z> -216.0 </z> </location>
      <static_friction> 0.8 </static_friction>
      <dynamic_friction> 0.5 </dynamic_friction>
      <rolling_friction> 0.02 </rolling_friction>
      <spring_coeff unit="LBS/FT"> 150000.0 </spring_coeff>
      <damping_coeff unit="LBS/FT/SEC"> 174605.0 </damping_coeff>
      <max_steer unit="DEG"> 0.0 </max_steer>
      <brake_group> RIGHT </brake_group>
    </contact>
  </ground_reactions>

  <!--
    Engines: four P&W JT9D-3 (the 747-100's engine), the file of the installed JSBSim package
    (jsbsim/engine/JT9D-3.xml) loaded by path, not copied. Locations [B747]; thrust line pitched
    up 2.5 deg [PAPER]. Engine 1 is the left outboard, 4 the right outboard.
  -->
  <propulsion>
    <engine file="JT9D-3">
      <feed>0</feed>
      <thruster file="direct">
        <location unit="IN"> <x> 1356.0 </x> <y> -820.0 </y> <z> -97.0 </z> </location>
        <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 2.5 </pitch> <yaw> 0.0 </yaw> </orient>
      </thruster>
    </engine>
    <engine file="JT9D-3">
      <feed>0</feed>
      <thruster file="direct">
        <location unit="IN"> <x> 996.0 </x> <y> -460.0 </y> <z> -121.0 </z> </location>
        <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 2.5 </pitch> <yaw> 0.0 </yaw> </orient>
      </thruster>
    </engine>
    <engine file="JT9D-3">
      <feed>0</feed>
      <thruster file="direct">
        <location unit="IN"> <x> 996.0 </x> <y> 460.0 </y> <z> -121.0 </z> </location>
        <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 2.5 </pitch> <yaw> 0.0 </yaw> </orient>
      </thruster>
    </engine>
    <engine file="JT9D-3">
      <feed>0</feed>
      <thruster file="direct">
        <location unit="IN"> <x> 1356.0 </x> <y> 820.0 </y> <z> -97.0 </z> </location>
        <orient unit="DEG"> <roll> 0.0 </roll> <pitch> 2.5 </pitch> <yaw> 0.0 </yaw> </orient>
      </thruster>
    </engine>
    <!-- One tank at the CG, so that its (frozen) contents neither move the CG nor add inertia. -->
    <tank type="FUEL">
      <location unit="IN"> <x> 1327.0 </x> <y> 0.0 </y> <z> -24.0 </z> </location>
      <capacity unit="LBS"> 80000.0 </capacity>
      <contents unit="LBS"> 40000.0 </contents>
    </tank>
  </propulsion>

  <flight_control name="ftac747 flight control">

    <!-- Eq. 17 uncertainty hooks (1 = nominal): force-factor = (1 + d_qbar)(1 + d_S) multiplies
         every aerodynamic term; chord-factor = 1 + d_cbar multiplies the pitch moments (twice
         the pitch damping terms, which also scale with cbar / 2V). metrics/Sw-sqft is left alone:
         JSBSim's aero/cl-squared keeps the wing area read at load. -->
    <property value="1.0"> ftac/uncertainty/force-factor </property>
    <property value="1.0"> ftac/uncertainty/chord-factor </property>

    <!-- 0: the throttles follow fcs/throttle-cmd-norm (JSBSim's trim drives them);
         1: they follow the thrust demands through the inverse thrust map (normal running). -->
    <property value="0"> ftac/engines/thrust-demand-mode </property>

    <!-- Commands written by the plant every step: degrees and newtons per engine. -->
    <property value="0.0"> ftac/cmd/elevator-inner-deg </property>
    <property value="0.0"> ftac/cmd/elevator-outer-deg </property>
    <property value="0.0"> ftac/cmd/stabilizer-deg </property>
    <property value="0.0"> ftac/cmd/engine-1-thrust-n </property>
    <property value="0.0"> ftac/cmd/engine-2-thrust-n </property>
    <property value="0.0"> ftac/cmd/engine-3-thrust-n </property>
    <property value="0.0"> ftac/cmd/engine-4-thrust-n </property>

    <!-- Fault stage, Eq. 19: u_F = gain * u + bias (bias in deg or N). -->
    <property value="1.0"> ftac/fault/elevator-inner/gain </property>
    <property value="0.0"> ftac/fault/elevator-inner/bias-deg </property>
    <property value="1.0"> ftac/fault/elevator-outer/gain </property>
    <property value="0.0"> ftac/fault/elevator-outer/bias-deg </property>
    <property value="1.0"> ftac/fault/stabilizer/gain </property>
    <property value="0.0"> ftac/fault/stabilizer/bias-deg </property>
    <property value="1.0"> ftac/fault/engine-1/gain </property>
    <property value="0.0"> ftac/fault/engine-1/bias-n </property>
    <property value="1.0"> ftac/fault/engine-2/gain </property>
    <property value="0.0"> ftac/fault/engine-2/bias-n </property>
    <property value="1.0"> ftac/fault/engine-3/gain </property>
    <property value="0.0"> ftac/fault/engine-3/bias-n </property>
    <property value="1.0"> ftac/fault/engine-4/gain </property>
    <property value="0.0"> ftac/fault/engine-4/bias-n </property>

    <!-- Thrust calibration of each engine: measured steady thrust over the map's prediction
         (set by the plant after trim; 1 = the engine file's map taken as exact). -->
    <property value="1.0"> ftac/engines/engine-1/thrust-calibration </property>
    <property value="1.0"> ftac/engines/engine-2/thrust-calibration </property>
    <property value="1.0"> ftac/engines/engine-3/thrust-calibration </property>
    <property value="1.0"> ftac/engines/engine-4/thrust-calibration </property>

    <!--
      Actuator model, selected by the plant at construction: ftac/actuators/model = 1
      "realistic", 0 "ideal". Each surface has two actuators fed by the same faulted command:
        *-actuator-realistic: first-order lag (JSBSim <lag> = 1/tau, rad/s), rate limit (deg/s)
                              and travel (deg), all from [LIM];
        *-actuator-ideal:     the paper's actuator, no lag and no rate limit; its travel comes
                              from properties, +/-90 deg (no limit in practice) except while a
                              hardover is active, when the plant sets it to the [LIM] travel so
                              that the hardover goes to the real stop.
      A switch passes the selected one on as fcs/<surface>-pos-deg. The plant sets the
      malfunction flags of the selected actuator.
    -->
    <property value="1"> ftac/actuators/model </property>
    <property value="-90.0"> ftac/actuators/elevator-inner/ideal-min-deg </property>
    <property value="90.0"> ftac/actuators/elevator-inner/ideal-max-deg </property>
    <property value="-90.0"> ftac/actuators/elevator-outer/ideal-min-deg </property>
    <property value="90.0"> ftac/actuators/elevator-outer/ideal-max-deg </property>
    <property value="-90.0"> ftac/actuators/stabilizer/ideal-min-deg </property>
    <property value="90.0"> ftac/actuators/stabilizer/ideal-max-deg </property>

    <channel name="pitch surfaces">

      <!-- Inner elevator -->
      <fcs_function name="ftac/fcs/elevator-inner/faulted-cmd-deg">
        <function>
          <sum>
            <product>
              <property> ftac/cmd/elevator-inner-deg </property>
              <property> ftac/fault/elevator-inner/gain </property>
            </product>
            <property> ftac/fault/elevator-inner/bias-deg </property>
          </sum>
        </function>
      </fcs_function>
      <actuator name="fcs/elevator-inner-actuator-realistic">
        <input> ftac/fcs/elevator-inner/faulted-cmd-deg </input>
        <lag> 20.0 </lag>                   <!-- [LIM] tau 0.05 s -->
        <rate_limit> 37.0 </rate_limit>    <!-- [LIM] deg/s -->
        <clipto>
          <min> -20.0 </min>                  <!-- [LIM] deg -->
          <max> 17.0 </max>                  <!-- [LIM] deg -->
        </clipto>
      </actuator>
      <actuator name="fcs/elevator-inner-actuator-ideal">
        <input> ftac/fcs/elevator-inner/faulted-cmd-deg </input>
        <clipto>
          <min> ftac/actuators/elevator-inner/ideal-min-deg </min>
          <max> ftac/actuators/elevator-inner/ideal-max-deg </max>
        </clipto>
      </actuator>
      <switch name="fcs/elevator-inner-pos-deg">
        <default value="fcs/elevator-inner-actuator-realistic"/>
        <test logic="AND" value="fcs/elevator-inner-actuator-ideal">
          ftac/actuators/model lt 0.5
        </test>
      </switch>
      <pure_gain name="fcs/elevator-inner-pos-rad">
        <input> fcs/elevator-inner-pos-deg </input>
        <gain> 0.017453292519943295 </gain>
      </pure_gain>

      <!-- Outer elevator -->
      <fcs_function name="ftac/fcs/elevator-outer/faulted-cmd-deg">
        <function>
          <sum>
            <product>
              <property> ftac/cmd/elevator-outer-deg </property>
              <property> ftac/fault/elevator-outer/gain </property>
            </product>
            <property> ftac/fault/elevator-outer/bias-deg </property>
          </sum>
        </function>
      </fcs_function>
      <actuator name="fcs/elevator-outer-actuator-realistic">
        <input> ftac/fcs/elevator-outer/faulted-cmd-deg </input>
        <lag> 20.0 </lag>                   <!-- [LIM] tau 0.05 s -->
        <rate_limit> 37.0 </rate_limit>    <!-- [LIM] deg/s -->
        <clipto>
          <min> -20.0 </min>                  <!-- [LIM] deg -->
          <max> 17.0 </max>                  <!-- [LIM] deg -->
        </clipto>
      </actuator>
      <actuator name="fcs/elevator-outer-actuator-ideal">
        <input> ftac/fcs/elevator-outer/faulted-cmd-deg </input>
        <clipto>
          <min> ftac/actuators/elevator-outer/ideal-min-deg </min>
          <max> ftac/actuators/elevator-outer/ideal-max-deg </max>
        </clipto>
      </actuator>
      <switch name="fcs/elevator-outer-pos-deg">
        <default value="fcs/elevator-outer-actuator-realistic"/>
        <test logic="AND" value="fcs/elevator-outer-actuator-ideal">
          ftac/actuators/model lt 0.5
        </test>
      </switch>
      <pure_gain name="fcs/elevator-outer-pos-rad">
        <input> fcs/elevator-outer-pos-deg </input>
        <gain> 0.017453292519943295 </gain>
      </pure_gain>

      <!-- Stabilizer. JSBSim's trim drives fcs/pitch-trim-cmd-norm in [-1, 1]; scaled onto the
           stabilizer's travel ([LIM], -12 ... +3 deg, zero-centred) it adds to the command. The
           plant folds the trimmed value into ftac/cmd/stabilizer-deg after trim and zeroes the
           pitch trim, so that its command is the whole stabilizer angle. -->
      <aerosurface_scale name="ftac/fcs/stabilizer/pitch-trim-deg">
        <input> fcs/pitch-trim-cmd-norm </input>
        <range> <min> -12.0 </min> <max> 3.0 </max> </range>
      </aerosurface_scale>
      <fcs_function name="ftac/fcs/stabilizer/faulted-cmd-deg">
        <function>
          <sum>
            <product>
              <sum>
                <property> ftac/cmd/stabilizer-deg </property>
                <property> ftac/fcs/stabilizer/pitch-trim-deg </property>
              </sum>
              <property> ftac/fault/stabilizer/gain </property>
            </product>
            <property> ftac/fault/stabilizer/bias-deg </property>
          </sum>
        </function>
      </fcs_function>
      <actuator name="fcs/stabilizer-actuator-realistic">
        <input> ftac/fcs/stabilizer/faulted-cmd-deg </input>
        <lag> 5.0 </lag>                   <!-- [LIM] tau 0.2 s -->
        <rate_limit> 0.5 </rate_limit>    <!-- [LIM] deg/s -->
        <clipto>
          <min> -12.0 </min>                  <!-- [LIM] deg -->
          <max> 3.0 </max>                  <!-- [LIM] deg -->
        </clipto>
      </actuator>
      <actuator name="fcs/stabilizer-actuator-ideal">
        <input> ftac/fcs/stabilizer/faulted-cmd-deg </input>
        <clipto>
          <min> ftac/actuators/stabilizer/ideal-min-deg </min>
          <max> ftac/actuators/stabilizer/ideal-max-deg </max>
        </clipto>
      </actuator>
      <switch name="fcs/stabilizer-pos-deg">
        <default value="fcs/stabilizer-actuator-realistic"/>
        <test logic="AND" value="fcs/stabilizer-actuator-ideal">
          ftac/actuators/model lt 0.5
        </test>
      </switch>
      <pure_gain name="fcs/stabilizer-pos-rad">
        <input> fcs/stabilizer-pos-deg </input>
        <gain> 0.017453292519943295 </gain>
      </pure_gain>

      <fcs_function name="fcs/elevator-drag-deflection-rad">
        <!-- sum of |deflection| of both elevators, for the deflection drag term -->
        <function>
          <sum>
            <abs> <property> fcs/elevator-inner-pos-rad </property> </abs>
            <abs> <property> fcs/elevator-outer-pos-rad </property> </abs>
          </sum>
        </function>
      </fcs_function>
    </channel>

    <!--
      Engines. Thrust demand (N per engine) -> fault stage -> inverse of the engine's steady
      thrust map -> throttle actuator (travel 0..1, no lag: the engine's own spool is the
      dynamics) -> fcs/throttle-pos-norm[i], which the engine reads.
      JSBSim turbine, steady state at throttle x:
        T = I + (Tmil - I) * M * x^2,  I = Tmil * IdleThrust(mach, density altitude),
        M = MilThrust(mach, density altitude), Tmil = 43,500 lbf (JT9D-3.xml <milthrust>),
      so x = sqrt((T / c - I) / ((Tmil - I) * M)) with c the measured calibration factor.
    -->
    <channel name="engines">
      <fcs_function name="ftac/fcs/engine-1/throttle-from-thrust">
        <function>
          <pow>
            <max>
              <value> 0.0 </value>
              <quotient>
                <difference>
                  <quotient>
                    <product>
                      <sum>
                        <product>
                          <property> ftac/cmd/engine-1-thrust-n </property>
                          <property> ftac/fault/engine-1/gain </property>
                        </product>
                        <property> ftac/fault/engine-1/bias-n </property>
                      </sum>
                      <value> 0.22480894309971047 </value>  <!-- N to lbf -->
                    </product>
                    <property> ftac/engines/engine-1/thrust-calibration </property>
                  </quotient>
                  <product>
                    <value> 43500.0 </value>
                    <property> propulsion/engine[0]/IdleThrust </property>
                  </product>
                </difference>
                <product>
                  <difference>
                    <value> 43500.0 </value>
                    <product>
                      <value> 43500.0 </value>
                      <property> propulsion/engine[0]/IdleThrust </property>
                    </product>
                  </difference>
                  <property> propulsion/engine[0]/MilThrust </property>
                </product>
              </quotient>
            </max>
            <value> 0.5 </value>
          </pow>
        </function>
      </fcs_function>
      <switch name="ftac/fcs/engine-1/throttle-input">
        <default value="ftac/fcs/engine-1/throttle-from-thrust"/>
        <test logic="AND" value="fcs/throttle-cmd-norm[0]">
          ftac/engines/thrust-demand-mode lt 0.5
        </test>
      </switch>
      <actuator name="fcs/throttle-1-actuator">
        <input> ftac/fcs/engine-1/throttle-input </input>
        <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>
        <output> fcs/throttle-pos-norm[0] </output>
      </actuator>

      <fcs_function name="ftac/fcs/engine-2/throttle-from-thrust">
        <function>
          <pow>
            <max>
              <value> 0.0 </value>
              <quotient>
                <difference>
                  <quotient>
                    <product>
                      <sum>
                        <product>
                          <property> ftac/cmd/engine-2-thrust-n </property>
                          <property> ftac/fault/engine-2/gain </property>
                        </product>
                        <property> ftac/fault/engine-2/bias-n </property>
                      </sum>
                      <value> 0.22480894309971047 </value>
                    </product>
                    <property> ftac/engines/engine-2/thrust-calibration </property>
                  </quotient>
                  <product>
                    <value> 43500.0 </value>
                    <property> propulsion/engine[1]/IdleThrust </property>
                  </product>
                </difference>
                <product>
                  <difference>
                    <value> 43500.0 </value>
                    <product>
                      <value> 43500.0 </value>
                      <property> propulsion/engine[1]/IdleThrust </property>
                    </product>
                  </difference>
                  <property> propulsion/engine[1]/MilThrust </property>
                </product>
              </quotient>
            </max>
            <value> 0.5 </value>
          </pow>
        </function>
      </fcs_function>
      <switch name="ftac/fcs/engine-2/throttle-input">
        <default value="ftac/fcs/engine-2/throttle-from-thrust"/>
        <test logic="AND" value="fcs/throttle-cmd-norm[1]">
          ftac/engines/thrust-demand-mode lt 0.5
        </test>
      </switch>
      <actuator name="fcs/throttle-2-actuator">
        <input> ftac/fcs/engine-2/throttle-input </input>
        <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>
        <output> fcs/throttle-pos-norm[1] </output>
      </actuator>

      <fcs_function name="ftac/fcs/engine-3/throttle-from-thrust">
        <function>
          <pow>
            <max>
              <value> 0.0 </value>
              <quotient>
                <difference>
                  <quotient>
                    <product>
                      <sum>
                        <product>
                          <property> ftac/cmd/engine-3-thrust-n </property>
                          <property> ftac/fault/engine-3/gain </property>
                        </product>
                        <property> ftac/fault/engine-3/bias-n </property>
                      </sum>
                      <value> 0.22480894309971047 </value>
                    </product>
                    <property> ftac/engines/engine-3/thrust-calibration </property>
                  </quotient>
                  <product>
                    <value> 43500.0 </value>
                    <property> propulsion/engine[2]/IdleThrust </property>
                  </product>
                </difference>
                <product>
                  <difference>
                    <value> 43500.0 </value>
                    <product>
                      <value> 43500.0 </value>
                      <property> propulsion/engine[2]/IdleThrust </property>
                    </product>
                  </difference>
                  <property> propulsion/engine[2]/MilThrust </property>
                </product>
              </quotient>
            </max>
            <value> 0.5 </value>
          </pow>
        </function>
      </fcs_function>
      <switch name="ftac/fcs/engine-3/throttle-input">
        <default value="ftac/fcs/engine-3/throttle-from-thrust"/>
        <test logic="AND" value="fcs/throttle-cmd-norm[2]">
          ftac/engines/thrust-demand-mode lt 0.5
        </test>
      </switch>
      <actuator name="fcs/throttle-3-actuator">
        <input> ftac/fcs/engine-3/throttle-input </input>
        <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>
        <output> fcs/throttle-pos-norm[2] </output>
      </actuator>

      <fcs_function name="ftac/fcs/engine-4/throttle-from-thrust">
        <function>
          <pow>
            <max>
              <value> 0.0 </value>
              <quotient>
                <difference>
                  <quotient>
                    <product>
                      <sum>
                        <product>
                          <property> ftac/cmd/engine-4-thrust-n </property>
                          <property> ftac/fault/engine-4/gain </property>
                        </product>
                        <property> ftac/fault/engine-4/bias-n </property>
                      </sum>
                      <value> 0.22480894309971047 </value>
                    </product>
                    <property> ftac/engines/engine-4/thrust-calibration </property>
                  </quotient>
                  <product>
                    <value> 43500.0 </value>
                    <property> propulsion/engine[3]/IdleThrust </property>
                  </product>
                </difference>
                <product>
                  <difference>
                    <value> 43500.0 </value>
                    <product>
                      <value> 43500.0 </value>
                      <property> propulsion/engine[3]/IdleThrust </property>
                    </product>
                  </difference>
                  <property> propulsion/engine[3]/MilThrust </property>
                </product>
              </quotient>
            </max>
            <value> 0.5 </value>
          </pow>
        </function>
      </fcs_function>
      <switch name="ftac/fcs/engine-4/throttle-input">
        <default value="ftac/fcs/engine-4/throttle-from-thrust"/>
        <test logic="AND" value="fcs/throttle-cmd-norm[3]">
          ftac/engines/thrust-demand-mode lt 0.5
        </test>
      </switch>
      <actuator name="fcs/throttle-4-actuator">
        <input> ftac/fcs/engine-4/throttle-input </input>
        <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>
        <output> fcs/throttle-pos-norm[3] </output>
      </actuator>
    </channel>

    <!--
      Lateral-directional hold, so that the longitudinal controllers fly a real airframe and
      not a drifting one: wings level and a yaw damper. Gains are the project's own, chosen for
      a roll mode near 1 rad/s with damping about 0.8 at 7 km, 230 m/s (aileron effectiveness
      and roll damping from [B747]); the yaw damper is [B747]'s (2 rad of rudder command per
      rad/s of yaw rate, authority +/-0.2 of full rudder). Pilot inputs fcs/aileron-cmd-norm and
      fcs/rudder-cmd-norm still add, so JSBSim's full trim can use them.
    -->
    <channel name="lateral-directional hold">
      <fcs_function name="ftac/fcs/wings-level-cmd-norm">
        <function>
          <sum>
            <property> fcs/aileron-cmd-norm </property>
            <product>
              <value> -1.714 </value>   <!-- = -0.6 rad/rad over 0.35 rad full aileron -->
              <property> attitude/phi-rad </property>
            </product>
            <product>
              <value> -1.0 </value>     <!-- = -0.35 rad per rad/s over 0.35 rad -->
              <property> velocities/p-aero-rad_sec </property>
            </product>
          </sum>
        </function>
        <clipto> <min> -1.0 </min> <max> 1.0 </max> </clipto>
      </fcs_function>
      <aerosurface_scale name="fcs/aileron-hold-pos-rad">
        <input> ftac/fcs/wings-level-cmd-norm </input>
        <range> <min> -0.35 </min> <max> 0.35 </max> </range>   <!-- [B747] travel -->
        <output> fcs/left-aileron-pos-rad </output>
      </aerosurface_scale>

      <pure_gain name="ftac/fcs/yaw-damper-cmd-norm">
        <input> velocities/r-aero-rad_sec </input>
        <gain> 2.0 </gain>                                     <!-- [B747] -->
        <clipto> <min> -0.2 </min> <max> 0.2 </max> </clipto>   <!-- [B747] -->
      </pure_gain>
      <summer name="ftac/fcs/rudder-sum-norm">
        <input> fcs/rudder-cmd-norm </input>
        <input> ftac/fcs/yaw-damper-cmd-norm </input>
        <clipto> <min> -1.0 </min> <max> 1.0 </max> </clipto>
      </summer>
      <aerosurface_scale name="fcs/rudder-hold-pos-rad">
        <input> ftac/fcs/rudder-sum-norm </input>
        <range> <min> -0.35 </min> <max> 0.35 </max> </range>   <!-- [B747] travel -->
        <output> fcs/rudder-pos-rad </output>
      </aerosurface_scale>
    </channel>
  </flight_control>

  <!--
    Aerodynamics. Every force term is qbar * S * C, every moment qbar * S * (cbar or b) * C;
    each carries the Eq. 17 factors (ftac/uncertainty/force-factor; chord-factor on pitch moments
    and, squared, on the pitch damping terms that scale with cbar / 2V).
    The package B747's single elevator (CL_de = 0.20 per rad, Cm_de = -1.30 ... -0.325 per rad
    from Mach 0 to 2, drag 0.055 per rad of |de|) is split equally between the inner and outer
    surfaces: each carries half. The stabilizer adds dCL/dih = 0.70 and dCm/dih = -2.7 per rad
    [SPEC, Roskam]; its deflection drag is not modelled (no source).
  -->
  <aerodynamics>

    <axis name="DRAG">
      <function name="aero/coefficient/CD0">
        <description> drag at zero lift, function of alpha [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <table>
            <independentVar> aero/alpha-rad </independentVar>
            <tableData>
              -1.5700  1.5000
              -0.2600  0.0340
               0.0000  0.0170
               0.2600  0.0340
               1.5700  1.5000
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/coefficient/CDi">
        <description> induced drag, 0.042 CL^2 [B747] </description>
        <!-- aero/cl-squared is JSBSim's (lift / (qbar S))^2: it already contains the force
             factor twice, so one division leaves the polar in the true CL times the factor. -->
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> aero/cl-squared </property>
          <quotient>
            <value> 1.0 </value>
            <property> ftac/uncertainty/force-factor </property>
          </quotient>
          <value> 0.0420 </value>
        </product>
      </function>
      <function name="aero/coefficient/CDmach">
        <description> wave drag, function of Mach [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <table>
            <independentVar> velocities/mach </independentVar>
            <tableData>
              0.0000  0.0000
              0.7900  0.0000
              1.1000  0.0230
              1.8000  0.0150
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/coefficient/CDbeta">
        <description> drag due to sideslip [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <table>
            <independentVar> aero/beta-rad </independentVar>
            <tableData>
              -1.5700  1.2300
              -0.2600  0.0500
               0.0000  0.0000
               0.2600  0.0500
               1.5700  1.2300
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/coefficient/CDde">
        <description> elevator deflection drag, 0.0275 per rad per surface (half of [B747]) </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> fcs/elevator-drag-deflection-rad </property>
          <value> 0.0275 </value>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/coefficient/CYb">
        <description> side force due to sideslip [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> aero/beta-rad </property>
          <value> -1.0000 </value>
        </product>
      </function>
    </axis>

    <axis name="LIFT">
      <function name="aero/coefficient/CLalpha">
        <description> lift due to alpha [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <table>
            <independentVar> aero/alpha-rad </independentVar>
            <tableData>
              -0.2000  -0.6800
               0.0000   0.2000
               0.2300   1.2000
               0.6000   0.6000
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/coefficient/CLq">
        <description> lift due to pitch rate, 5.0 per rad [SPEC, Heffley] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> aero/ci2vel </property>
          <property> velocities/q-aero-rad_sec </property>
          <value> 5.0 </value>
        </product>
      </function>
      <function name="aero/coefficient/CLadot">
        <description> lift due to alpha rate, 7.0 per rad [SPEC, Roskam] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> aero/ci2vel </property>
          <property> aero/alphadot-rad_sec </property>
          <value> 7.0 </value>
        </product>
      </function>
      <function name="aero/coefficient/CLde_inner">
        <description> lift due to the inner elevator, 0.10 per rad (half of [B747]) </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> fcs/elevator-inner-pos-rad </property>
          <value> 0.10 </value>
        </product>
      </function>
      <function name="aero/coefficient/CLde_outer">
        <description> lift due to the outer elevator, 0.10 per rad (half of [B747]) </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> fcs/elevator-outer-pos-rad </property>
          <value> 0.10 </value>
        </product>
      </function>
      <function name="aero/coefficient/CLih">
        <description> lift due to the stabilizer, 0.70 per rad [SPEC, Roskam] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> fcs/stabilizer-pos-rad </property>
          <value> 0.70 </value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/coefficient/Clb">
        <description> roll moment due to sideslip [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> aero/beta-rad </property>
          <value> -0.1000 </value>
        </product>
      </function>
      <function name="aero/coefficient/Clp">
        <description> roll damping [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> aero/bi2vel </property>
          <property> velocities/p-aero-rad_sec </property>
          <value> -0.4000 </value>
        </product>
      </function>
      <function name="aero/coefficient/Clr">
        <description> roll moment due to yaw rate [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> aero/bi2vel </property>
          <property> velocities/r-aero-rad_sec </property>
          <value> 0.1500 </value>
        </product>
      </function>
      <function name="aero/coefficient/Clda">
        <description> roll moment due to aileron, function of Mach [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> fcs/left-aileron-pos-rad </property>
          <table>
            <independentVar> velocities/mach </independentVar>
            <tableData>
              0.0000  0.1000
              2.0000  0.0330
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/coefficient/Cldr">
        <description> roll moment due to rudder [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> fcs/rudder-pos-rad </property>
          <value> 0.0100 </value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/coefficient/Cmalpha">
        <description> pitch moment due to alpha, about the AERORP [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> aero/alpha-rad </property>
          <value> -0.7000 </value>
        </product>
      </function>
      <function name="aero/coefficient/Cmde_inner">
        <description> pitch moment due to the inner elevator, half of [B747]'s Mach table </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> fcs/elevator-inner-pos-rad </property>
          <table>
            <independentVar> velocities/mach </independentVar>
            <tableData>
              0.0000  -0.6500
              2.0000  -0.1625
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/coefficient/Cmde_outer">
        <description> pitch moment due to the outer elevator, half of [B747]'s Mach table </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> fcs/elevator-outer-pos-rad </property>
          <table>
            <independentVar> velocities/mach </independentVar>
            <tableData>
              0.0000  -0.6500
              2.0000  -0.1625
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/coefficient/Cmih">
        <description> pitch moment due to the stabilizer, -2.7 per rad [SPEC, Roskam] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> fcs/stabilizer-pos-rad </property>
          <value> -2.7 </value>
        </product>
      </function>
      <function name="aero/coefficient/Cmq">
        <description> pitch damping [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> aero/ci2vel </property>
          <property> velocities/q-aero-rad_sec </property>
          <value> -21.0000 </value>
        </product>
      </function>
      <function name="aero/coefficient/Cmadot">
        <description> pitch moment due to alpha rate [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> ftac/uncertainty/chord-factor </property>
          <property> aero/ci2vel </property>
          <property> aero/alphadot-rad_sec </property>
          <value> -4.0000 </value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/coefficient/Cnb">
        <description> weathercock stability [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> aero/beta-rad </property>
          <value> 0.1200 </value>
        </product>
      </function>
      <function name="aero/coefficient/Cnr">
        <description> yaw damping [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> aero/bi2vel </property>
          <property> velocities/r-aero-rad_sec </property>
          <value> -0.1500 </value>
        </product>
      </function>
      <function name="aero/coefficient/Cndr">
        <description> yaw moment due to rudder [B747] </description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> ftac/uncertainty/force-factor </property>
          <property> fcs/rudder-pos-rad </property>
          <value> -0.1000 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
