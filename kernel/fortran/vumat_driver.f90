!> Test driver of the VUMAT shim (vumat_hfdem.f90) and of module hfdem.
!>
!> Goal: the Fortran path (VUMAT arrays -> C ABI -> Rust kernel) gives bit
!> for bit the reference histories of tests/reference/capi_histories.tsv
!> (made by tests/tests/capi_histories.rs from the Rust integrate_block).
!> Setup: one block of 4 cohesive points (mode I at two strengths, mixed
!> mode, shear under closing), 48 increments fed as Abaqus would: strain
!> increments (T0 = 1, so strain = separation), per-point strengths in
!> state variable 7; a packaging call first.
!> Expected: tractions (stressNew), kernel state (state 4-6), total
!> separation (state 1-3) and the deletion flag (state 8) equal the
!> reference exactly; the module's status checks hold.
!>
!> Usage: vumat_driver REFERENCE.tsv; prints 'N passed, N failed'.
program vumat_driver
  use, intrinsic :: iso_c_binding
  use hfdem
  implicit none
  integer, parameter :: NP = 4, MAXSTEP = 256, NSTATEV = 8, NPROPS = 9
  real(c_double), parameter :: props(NPROPS) = [4.6d7, 4.6d7, 440.0d0, 440.0d0, 0.04d0, 0.04d0, &
                                                2.0d0, 0.0d0, 1.0d0]
  real(c_double) :: strength(NP), opening(NP, 3, 0:MAXSTEP - 1), want(NP, 6, 0:MAXSTEP - 1)
  integer :: want_failed(NP, 0:MAXSTEP - 1)
  integer :: nsteps, passed, failed
  character(len=4096) :: path

  passed = 0
  failed = 0
  if (command_argument_count() /= 1) then
    write (*, '(a)') 'usage: vumat_driver REFERENCE.tsv'
    error stop 2
  end if
  call get_command_argument(1, path)
  call read_reference(trim(path))
  call module_checks()
  call run_vumat()
  write (*, '(i0,a,i0,a)') passed, ' passed, ', failed, ' failed'
  if (failed > 0) error stop 1

contains

  subroutine expect(name, ok)
    character(len=*), intent(in) :: name
    logical, intent(in) :: ok
    if (ok) then
      passed = passed + 1
    else
      failed = failed + 1
      write (*, '(a,a)') 'FAIL ', name
    end if
  end subroutine

  subroutine read_reference(file)
    character(len=*), intent(in) :: file
    character(len=512) :: line
    integer :: unit, ios, step, p, flag
    integer(c_int64_t) :: bits(10)
    open (newunit=unit, file=file, status='old', action='read', iostat=ios)
    if (ios /= 0) then
      write (*, '(a,a)') 'cannot open ', file
      error stop 2
    end if
    nsteps = 0
    do
      read (unit, '(a)', iostat=ios) line
      if (ios /= 0) exit
      if (line(1:1) == '#' .or. len_trim(line) == 0) cycle
      read (line, '(i4,1x,i2,10(1x,z16),1x,i1)') step, p, bits, flag
      strength(p + 1) = transfer(bits(1), 1.0_c_double)
      opening(p + 1, :, step) = transfer(bits(2:4), [1.0_c_double])
      want(p + 1, :, step) = transfer(bits(5:10), [1.0_c_double])
      want_failed(p + 1, step) = flag
      nsteps = max(nsteps, step + 1)
    end do
    close (unit)
    if (nsteps == 0) error stop 2
  end subroutine

  logical function same(a, b)
    real(c_double), intent(in) :: a(:), b(:)
    same = all(transfer(a, 1_c_int64_t, size(a)) == transfer(b, 1_c_int64_t, size(b)))
  end function

  !> Statuses of the binding itself: counts, version, bad properties.
  subroutine module_checks()
    type(hfdem_law_f64) :: law
    type(hfdem_block) :: block
    type(hfdem_report) :: report
    character(kind=c_char) :: msg(24)
    real(c_double) :: bad(8)
    real(c_double), target :: s(2), op(3, 2)
    ! Written by C through c_loc pointers: volatile, or an optimising
    ! compiler may keep the values from before the call.
    real(c_double), target, volatile :: st(3, 2), tr(3, 2)
    integer(c_int32_t) :: status
    call expect('nstatev', hfdem_nstatev() == HFDEM_N_STATEV)
    call expect('nprops', hfdem_nprops() == HFDEM_N_PROPS)
    call expect('version', len(hfdem_version()) > 0)
    ! Fortran may evaluate the operands of .and. in any order, or not at
    ! all: every call gets its own statement.
    status = hfdem_law_init_f64(law, props, 7_c_int32_t, msg, int(size(msg), c_size_t))
    call expect('nprops_wrong', status == HFDEM_FAILED)
    call expect('message_truncated', len(hfdem_message(msg)) == size(msg) - 1)
    bad = props(1:8)
    bad(5) = -1.0d0
    status = hfdem_law_init_f64(law, bad, 8_c_int32_t, msg, int(size(msg), c_size_t))
    call expect('negative_g1c', status == HFDEM_FAILED)
    status = hfdem_law_init_f64(law, props, 8_c_int32_t, msg, int(size(msg), c_size_t))
    call expect('init_ok', status == HFDEM_OK)
    call expect('message_empty', len(hfdem_message(msg)) == 0)
    call expect('strength_limit', hfdem_strength_limit_f64(law) > 440.0d0)
    status = hfdem_integrate_f64(law, block, report)
    call expect('nblock_zero', status == HFDEM_OK)
    block%nblock = 2
    status = hfdem_integrate_f64(law, block, report)
    call expect('null_arrays', status == HFDEM_FAILED .and. report%error == 5)
    ! Component-fastest a(3, nblock); the second point has an inadmissible strength.
    s = [440.0d0, 1.0d9]
    op = reshape([5.0d-5, 0.0d0, 0.0d0, 5.0d-5, 0.0d0, 0.0d0], [3, 2])
    st = 0.0d0
    block%strength = hfdem_array(c_loc(s), 1_c_size_t, 0_c_size_t)
    block%opening = hfdem_array(c_loc(op), 3_c_size_t, 1_c_size_t)
    block%state_old = hfdem_array(c_loc(st), 3_c_size_t, 1_c_size_t)
    block%state_new = hfdem_array(c_loc(st), 3_c_size_t, 1_c_size_t)
    block%traction = hfdem_array(c_loc(tr), 3_c_size_t, 1_c_size_t)
    status = hfdem_integrate_f64(law, block, report)
    call expect('unreliable', status == HFDEM_UNRELIABLE .and. report%n_invalid_strength == 1 &
                              .and. report%first_rejected == 1)
    call expect('damaged', st(2, 1) > 0.0d0 .and. st(2, 1) < 1.0d0 .and. tr(1, 1) < 440.0d0)
    call expect('rejected_kept', all(st(:, 2) == 0.0d0) .and. all(tr(:, 2) == 0.0d0))
    call bk_check()
    call facet_check()
  end subroutine

  !> The six-node facet element: a right triangle of legs 1 mm (area
  !> 0.5 mm^2), side B opened uniformly by 1e-6 mm along z (below onset):
  !> K1 d A on B, the opposite on A, in both rules.
  subroutine facet_check()
    type(hfdem_law_f64) :: law
    type(hfdem_facet_in_f64) :: input
    type(hfdem_facet_out_f64) :: out
    character(kind=c_char) :: msg(8)
    integer(c_int32_t) :: status, rule
    real(c_double) :: on_a, on_b, want
    status = hfdem_law_init_f64(law, props, 8_c_int32_t, msg, int(size(msg), c_size_t))
    input%reference = [0.0d0, 0.0d0, 0.0d0, 1.0d0, 0.0d0, 0.0d0, 0.0d0, 1.0d0, 0.0d0]
    input%displacement = 0.0d0
    input%displacement(12:18:3) = 1.0d-6
    input%strength = 440.0d0
    want = 4.6d7 * 1.0d-6 * 0.5d0
    do rule = HFDEM_RULE_NODAL, HFDEM_RULE_GAUSS
      status = hfdem_facet_f64(law, rule, input, out)
      on_a = out%force(3) + out%force(6) + out%force(9)
      on_b = out%force(12) + out%force(15) + out%force(18)
      call expect('facet_status', status == HFDEM_OK)
      call expect('facet_force', abs(on_b - want) < 1.0d-9 .and. abs(on_a + want) < 1.0d-9)
      call expect('facet_area', abs(out%area - 0.5d0) < 1.0d-15)
    end do
    status = hfdem_facet_f64(law, 7_c_int32_t, input, out)
    call expect('facet_bad_rule', status == HFDEM_FAILED)
  end subroutine

  !> Benzeggagh-Kenane (law options 2) on MOOSE's bilinear_mixed_energy
  !> test: penalty 100, G1c = 1, G_shear_c = 2, strengths 1, eta = 2, the
  !> normal and shear openings 3t to t = 2 in ten steps; MOOSE's gold
  !> dissipated energy is 1.25 (docs/theory.md#mixed-mode-criteria).
  subroutine bk_check()
    type(hfdem_law_f64) :: law
    type(hfdem_block) :: block
    type(hfdem_report) :: report
    character(kind=c_char) :: msg(160)
    real(c_double), parameter :: moose(8) = [100.0d0, 100.0d0, 1.0d0, 1.0d0, 1.0d0, 2.0d0, 2.0d0, 2.0d0]
    real(c_double), target :: s(1), op(3)
    real(c_double), target, volatile :: st(3), tr(3)
    integer(c_int32_t) :: status
    integer :: i
    logical :: ok
    status = hfdem_law_init_f64(law, moose, 8_c_int32_t, msg, int(size(msg), c_size_t))
    call expect('bk_init', status == HFDEM_OK)
    s = 1.0d0
    st = 0.0d0
    block%nblock = 1
    block%strength = hfdem_array(c_loc(s), 1_c_size_t, 0_c_size_t)
    block%opening = hfdem_array(c_loc(op), 3_c_size_t, 1_c_size_t)
    block%state_old = hfdem_array(c_loc(st), 3_c_size_t, 1_c_size_t)
    block%state_new = hfdem_array(c_loc(st), 3_c_size_t, 1_c_size_t)
    block%traction = hfdem_array(c_loc(tr), 3_c_size_t, 1_c_size_t)
    ok = .true.
    do i = 1, 10
      op = [0.6d0 * i, 0.6d0 * i, 0.0d0]
      status = hfdem_integrate_f64(law, block, report)
      if (status /= HFDEM_OK) ok = .false.
    end do
    call expect('bk_integrated', ok)
    call expect('bk_failed', st(2) == 1.0d0)
    call expect('bk_moose_energy', abs(st(3) - 1.25d0) <= 1.0d-12 * 1.25d0)
  end subroutine

  !> The reference histories through the VUMAT interface.
  subroutine run_vumat()
    real(c_double) :: strainInc(NP, 3), stressOld(NP, 3), stressNew(NP, 3)
    real(c_double) :: stateOld(NP, NSTATEV), stateNew(NP, NSTATEV)
    real(c_double) :: enerInternOld(NP), enerInternNew(NP), enerInelasOld(NP), enerInelasNew(NP)
    real(c_double) :: density(NP), coordMp(NP, 3), charLength(NP), temp(NP), dummy(NP, 6)
    character(len=80) :: cmname
    integer :: step, p
    logical :: ok_traction, ok_state, ok_sep, ok_flag

    cmname = 'HFDEM-ALUMINA'
    density = 3.8d-9
    coordMp = 0.0d0
    charLength = 0.1d0
    temp = 293.0d0
    dummy = 0.0d0
    stressOld = 0.0d0
    enerInternOld = 0.0d0
    enerInelasOld = 0.0d0
    stateOld = 0.0d0
    stateOld(:, 7) = strength
    stateOld(:, 8) = 1.0d0

    ! Packaging call: elastic probe, state unchanged.
    strainInc = 1.0d-7
    call vumat(NP, 1, 2, NSTATEV, 0, NPROPS, 0, 0.0d0, 0.0d0, 1.0d-9, cmname, coordMp, charLength, &
               props, density, strainInc, dummy, temp, dummy, dummy, dummy, &
               stressOld, stateOld, enerInternOld, enerInelasOld, temp, dummy, dummy, dummy, &
               stressNew, stateNew, enerInternNew, enerInelasNew)
    call expect('packaging_elastic', all(stressNew(:, 1) == props(1) * 1.0d-7) &
                                     .and. all(stateNew == stateOld))

    do step = 0, nsteps - 1
      if (step == 0) then
        strainInc = opening(:, :, 0)
      else
        strainInc = opening(:, :, step) - opening(:, :, step - 1)
      end if
      call vumat(NP, 1, 2, NSTATEV, 0, NPROPS, 0, step * 1.0d-9, step * 1.0d-9 + 1.0d-9, 1.0d-9, &
                 cmname, coordMp, charLength, props, density, strainInc, dummy, temp, dummy, dummy, dummy, &
                 stressOld, stateOld, enerInternOld, enerInelasOld, temp, dummy, dummy, dummy, &
                 stressNew, stateNew, enerInternNew, enerInelasNew)
      do p = 1, NP
        ok_traction = same(stressNew(p, :), want(p, 1:3, step))
        ok_state = same(stateNew(p, 4:6), want(p, 4:6, step))
        ok_sep = same(stateNew(p, 1:3), opening(p, :, step))
        ok_flag = nint(stateNew(p, 8)) == 1 - want_failed(p, step)
        if (.not. (ok_traction .and. ok_state .and. ok_sep .and. ok_flag)) then
          write (*, '(a,i0,a,i0,4(1x,l1))') 'step ', step, ' point ', p - 1, ok_traction, ok_state, &
            ok_sep, ok_flag
        end if
        call expect('vumat_traction', ok_traction)
        call expect('vumat_state', ok_state)
        call expect('vumat_separation', ok_sep)
        call expect('vumat_delete_flag', ok_flag)
      end do
      call expect('energy_finite', all(enerInelasNew >= enerInelasOld) .and. all(abs(enerInternNew) < 1.0d30))
      stressOld = stressNew
      stateOld = stateNew
      enerInternOld = enerInternNew
      enerInelasOld = enerInelasNew
    end do
    call expect('all_failed_at_end', all(nint(stateOld(:, 8)) == 0))
  end subroutine

end program vumat_driver
